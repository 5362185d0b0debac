// docs/plant-canopen.md must show the dictionaries the nodes really build.
#include "plant/canopen/object_table.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "plant/canopen/drive_node.hpp"
#include "plant/canopen/encoder_node.hpp"
#include "plant/canopen/receiver_node.hpp"

namespace zenith::plant::canopen {
namespace {

struct NoSource final : EncoderSource {
  std::uint32_t position_counts(std::int64_t) noexcept override { return 0; }
};

struct NoReceiverSource final : ReceiverSource {
  ReceiverReading reading_at(std::int64_t) noexcept override { return {}; }
};

std::string read_doc() {
  std::ifstream in(ZENITH_PLANT_CANOPEN_DOC);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ObjectTable, RowsShowTypeAccessDefaultAndRange) {
  ObjectDictionary od;
  od.add(0x1017, 0, DataType::kUnsigned16, Access::kReadWrite, 100, "heartbeat");
  od.add(0x605A, 0, DataType::kInteger16, Access::kReadWrite, 0xFFFF, {-1, 8}, "qs");
  od.add(0x1000, 0, DataType::kUnsigned32, Access::kConst, 0x196, "type");
  const std::string t = object_table_markdown(od);
  EXPECT_NE(t.find("| 0x1017 | 0 | heartbeat | UNSIGNED16 | rw | 100 |  |\n"), std::string::npos)
      << t;
  EXPECT_NE(t.find("| 0x605A | 0 | qs | INTEGER16 | rw | -1 | -1..8 |\n"), std::string::npos) << t;
  EXPECT_NE(t.find("| 0x1000 | 0 | type | UNSIGNED32 | const | 0x00000196 |  |\n"),
            std::string::npos)
      << t;
}

TEST(ObjectTable, DocumentHoldsTheEncoderAndDriveDictionaries) {
  const std::string doc = read_doc();
  ASSERT_FALSE(doc.empty()) << "cannot read " << ZENITH_PLANT_CANOPEN_DOC;
  NoSource source;
  const EncoderNode encoder(EncoderConfig{}, source);
  const DriveNode drive{DriveConfig{}};
  const std::string encoder_table = object_table_markdown(encoder.object_dictionary());
  const std::string drive_table = object_table_markdown(drive.object_dictionary());
  EXPECT_NE(doc.find(encoder_table), std::string::npos) << "encoder table:\n" << encoder_table;
  EXPECT_NE(doc.find(drive_table), std::string::npos) << "drive table:\n" << drive_table;
}

TEST(ObjectTable, DocumentHoldsTheReceiverDictionary) {
  const std::string doc = read_doc();
  ASSERT_FALSE(doc.empty()) << "cannot read " << ZENITH_PLANT_CANOPEN_DOC;
  NoReceiverSource source;
  const ReceiverNode receiver(ReceiverConfig{}, source);
  const std::string table = object_table_markdown(receiver.object_dictionary());
  EXPECT_NE(doc.find(table), std::string::npos) << "receiver table:\n" << table;
}

}  // namespace
}  // namespace zenith::plant::canopen
