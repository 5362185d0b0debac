#include "plant/canopen/object_dictionary.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace zenith::plant::canopen {
namespace {

TEST(ObjectDictionary, FindsEntriesAndSaysWhyNot) {
  ObjectDictionary od;
  od.add(0x1018, 0, DataType::kUnsigned8, Access::kConst, 4, "n");
  od.add(0x1018, 1, DataType::kUnsigned32, Access::kReadOnly, 0x1234, "vendor");
  const Lookup hit = od.find(0x1018, 1);
  ASSERT_NE(hit.entry, nullptr);
  EXPECT_EQ(hit.entry->value, 0x1234u);
  EXPECT_EQ(od.find(0x1018, 7).entry, nullptr);
  EXPECT_EQ(od.find(0x1018, 7).abort, can::SdoAbortCode::kSubindexDoesNotExist);
  EXPECT_EQ(od.find(0x2000, 0).abort, can::SdoAbortCode::kObjectDoesNotExist);
  EXPECT_TRUE(od.handle_of(0x1018, 1).valid());
  EXPECT_FALSE(od.handle_of(0x1018, 2).valid());
}

TEST(ObjectDictionary, ValuesAreCutToTheirSizeAndSignedOnesSignExtend) {
  ObjectDictionary od;
  const EntryHandle u8 = od.add(0x2000, 0, DataType::kUnsigned8, Access::kReadWrite, 0x1FF, "a");
  const EntryHandle i8 = od.add(0x2001, 0, DataType::kInteger8, Access::kReadWrite, 0xFD, "b");
  const EntryHandle i16 = od.add(0x2002, 0, DataType::kInteger16, Access::kReadWrite, 0, "c");
  EXPECT_EQ(od.get(u8), 0xFFu);
  EXPECT_EQ(od.get_numeric(i8), -3);
  od.set(i16, 0xFFFF8000u);
  EXPECT_EQ(od.get(i16), 0x8000u);
  EXPECT_EQ(od.get_numeric(i16), -32768);
  EXPECT_EQ(numeric_value(DataType::kInteger32, 0xFFFFFFFFu), -1);
  EXPECT_EQ(numeric_value(DataType::kUnsigned32, 0xFFFFFFFFu), 0xFFFFFFFFll);
}

TEST(ObjectDictionary, RestoresPowerOnValuesOfAnIndexRangeOnly) {
  ObjectDictionary od;
  const EntryHandle comm = od.add(0x1017, 0, DataType::kUnsigned16, Access::kReadWrite, 100, "hb");
  const EntryHandle app = od.add(0x6200, 0, DataType::kUnsigned16, Access::kReadWrite, 10, "t");
  od.set(comm, 5);
  od.set(app, 20);
  od.restore_power_on(0x1000, 0x1FFF);
  EXPECT_EQ(od.get(comm), 100u);
  EXPECT_EQ(od.get(app), 20u);
  od.restore_power_on(0x2000, 0xFFFF);
  EXPECT_EQ(od.get(app), 10u);
}

TEST(ObjectDictionary, RefusesDuplicatesAndOverflowAtConstruction) {
  ObjectDictionary od;
  od.add(0x2000, 0, DataType::kUnsigned8, Access::kReadWrite, 0, "x");
  EXPECT_THROW(od.add(0x2000, 0, DataType::kUnsigned8, Access::kReadWrite, 0, "x"),
               std::logic_error);
  for (std::size_t i = 1; i < ObjectDictionary::kCapacity; ++i) {
    od.add(0x2000, static_cast<std::uint8_t>(i), DataType::kUnsigned8, Access::kReadWrite, 0, "x");
  }
  EXPECT_EQ(od.size(), ObjectDictionary::kCapacity);
  EXPECT_THROW(od.add(0x3000, 0, DataType::kUnsigned8, Access::kReadWrite, 0, "x"),
               std::logic_error);
}

}  // namespace
}  // namespace zenith::plant::canopen
