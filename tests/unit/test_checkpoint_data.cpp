// CheckpointData, the byte stream of a checkpoint (kernel/src/output/checkpoint.cpp):
// what is put is got back in the same order, empty values included.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "alula/kernel/checkpoint.hpp"
#include "alula/kernel/error.hpp"

using alula::kernel::CheckpointData;

// An empty vector (a model without probe integrals) read back: its data() is null, and
// get_raw passed that to memcpy, undefined even for no bytes (the sanitizer build's
// UBSan stopped every resumed run in ProbeIntegrals::load).
TEST(CheckpointData, EmptyValuesRoundTrip) {
  CheckpointData d;
  d.put(std::vector<double>{});
  d.put(std::string());
  d.put(std::vector<double>{1.5, -2.0});
  d.put(3.25);
  d.put(7LL);
  CheckpointData r;
  r.bytes() = d.bytes();
  EXPECT_TRUE(r.get_doubles().empty());
  EXPECT_TRUE(r.get_string().empty());
  EXPECT_EQ(r.get_doubles(), (std::vector<double>{1.5, -2.0}));
  EXPECT_EQ(r.get_double(), 3.25);
  EXPECT_EQ(r.get_long(), 7LL);
  // Nothing left: a further read is a truncated checkpoint.
  EXPECT_THROW(r.get_long(), alula::kernel::KernelError);
}
