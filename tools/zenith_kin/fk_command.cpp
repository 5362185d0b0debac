#include "tools/zenith_kin/fk_command.hpp"
#include <stdexcept>
namespace zenith::tools {
std::string run_fk_command(const std::vector<double>&, const std::string&, bool) {
  throw std::runtime_error("fk: pending");
}
}  // namespace zenith::tools
