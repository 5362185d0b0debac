// Errors from setting up DDS entities. Only set-up code throws; per-cycle writes return a status
// and are counted instead.
#pragma once

#include <dds/dds.h>

#include <stdexcept>
#include <string>

namespace zenith::dds {

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws DdsError("<what>: <Cyclone's reason>") when `entity_or_rc` is negative; returns it
/// otherwise (an entity handle or DDS_RETCODE_OK).
dds_entity_t check(dds_entity_t entity_or_rc, const std::string& what);

}  // namespace zenith::dds
