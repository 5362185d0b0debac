#include "tools/dds/contract/topics.hpp"

namespace zenith::dds::contract {

QosPtr make_qos(TopicQos qos) {
  switch (qos) {
    case TopicQos::kLatestState:
      return latest_state_qos();
    case TopicQos::kReliableStream:
      break;
  }
  return reliable_stream_qos();
}

}  // namespace zenith::dds::contract
