// The manifest's versioning rules (docs/sdk.md, Versioning), across the 1.0 -> 1.1 minor
// bump of the unsteady vortex lattice and across a major bump: a plugin of an older
// minor loads under a newer kernel, a plugin of a newer minor is refused by an older
// kernel, a plugin of another major is refused. The older kernel is this one's check
// with its minor set back (check_manifest's kernel_minor).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "alula/kernel/error.hpp"
#include "alula/kernel/loader.hpp"

using namespace alula::kernel;

namespace {

const std::filesystem::path kTestPlugins = ALULA_TEST_PLUGIN_DIR;

std::string refusal(const LoadedPlugin& p, uint32_t kernel_minor) {
  try {
    check_manifest(*p.manifest, p.path, true, kernel_minor);
  } catch (const PluginError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(AbiVersions, AnOlderMinorLoadsAndANewerOneIsRefused) {
  Loader loader;
  const LoadedPlugin& v10 = loader.load(kTestPlugins / "libalula_test_abi_minor0.so");
  const LoadedPlugin& v11 = loader.load(kTestPlugins / "libalula_test_abi_minor1.so");
  ASSERT_EQ(v10.manifest->abi_minor, 0u);
  ASSERT_EQ(v11.manifest->abi_minor, 1u);
  // A 1.0 plugin under kernels 1.0, 1.1 and this one.
  for (uint32_t k = 0; k <= ALULA_ABI_MINOR; ++k) EXPECT_EQ(refusal(v10, k), "") << k;
  // A 1.1 plugin under a 1.0 kernel: refused, saying both minors and what to do.
  const std::string e = refusal(v11, 0);
  EXPECT_NE(e.find("built for ABI 1.1, this kernel supports up to 1.0"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("update Alula, or rebuild the plugin"), std::string::npos) << e;
  EXPECT_EQ(refusal(v11, 1), "");
  EXPECT_EQ(refusal(v11, ALULA_ABI_MINOR), "");
}

TEST(AbiVersions, AnotherMajorIsRefusedWhateverTheMinor) {
  Loader loader;
  try {
    loader.load(kTestPlugins / "libalula_test_bad_major.so");
    FAIL() << "a plugin of ABI major " << ALULA_ABI_MAJOR + 1 << " loaded";
  } catch (const PluginError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("ABI major " + std::to_string(ALULA_ABI_MAJOR + 1) +
                     ", this kernel has ABI major " + std::to_string(ALULA_ABI_MAJOR)),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("rebuild the plugin against this SDK"), std::string::npos) << m;
  }
}
