#include "gesim/exec/configuration.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"

namespace gesim::exec {
namespace {

Configuration Make(int e, int i, const std::string& backend, int gpus, GpuInterface interface) {
  Configuration c;
  c.explicit_threads = e;
  c.implicit_threads = i;
  c.backend = backend;
  c.gpus = gpus;
  c.gpu_interface = interface;
  return c;
}

TEST(Configuration, DefaultKeyIsTheDocumentedText) {
  EXPECT_EQ(Configuration{}.Key(), "E=1 I=1 backend=dense-small gpus=0");
  EXPECT_EQ(Make(2, 1, "dense-small", 0, GpuInterface::kDevice).Key(),
            "E=2 I=1 backend=dense-small gpus=0");
}

TEST(Configuration, KeyRoundTrips) {
  const std::vector<Configuration> configurations = {
      Configuration{},
      Make(4, 2, "terminal=dense-blis,structural=dense-small", 0, GpuInterface::kDevice),
      Make(2, 8, "leg3=sparse-klu,dense-small", 1, GpuInterface::kDevice),
      Make(3, 1, "gpu-dense", 2, GpuInterface::kHostSolve),
      Make(16, 16, "structural=gpu-batched,terminal=dense-lapack", 16, GpuInterface::kHostSolve),
  };
  for (const Configuration& c : configurations) {
    const std::string key = c.Key();
    EXPECT_EQ(Configuration::FromKey(key), c) << key;
    EXPECT_EQ(Configuration::FromKey(key).Key(), key);
  }
}

TEST(Configuration, InterfaceIsWrittenOnlyWhenItMatters) {
  EXPECT_EQ(Make(2, 1, "gpu-dense", 1, GpuInterface::kHostSolve).Key(),
            "E=2 I=1 backend=gpu-dense gpus=1 interface=host-solve");
  EXPECT_EQ(Make(2, 1, "gpu-dense", 1, GpuInterface::kDevice).Key(),
            "E=2 I=1 backend=gpu-dense gpus=1");
  // Without GPUs the interface means nothing, so it does not make another configuration.
  EXPECT_EQ(Make(2, 1, "dense-small", 0, GpuInterface::kHostSolve).Key(),
            Make(2, 1, "dense-small", 0, GpuInterface::kDevice).Key());
}

TEST(Configuration, BlanksInTheBackendTextMakeNoOtherKey) {
  const Configuration spaced =
      Make(1, 1, "structural=sparse-klu, dense-small", 0, GpuInterface::kDevice);
  EXPECT_EQ(spaced.Key(), "E=1 I=1 backend=structural=sparse-klu,dense-small gpus=0");
  EXPECT_EQ(Configuration::FromKey(spaced.Key()).backend, "structural=sparse-klu,dense-small");
}

TEST(Configuration, FromKeyAcceptsAnyOrderAndTheCommaSpelling) {
  const Configuration c = Configuration::FromKey("gpus=1, interface=host-solve backend=x E=3 I=2");
  EXPECT_EQ(c, Make(3, 2, "x", 1, GpuInterface::kHostSolve));
}

TEST(Configuration, BadKeysAreArgumentErrors) {
  for (const std::string bad :
       {"", "E=1", "E=1 I=1 backend=dense-small", "E=0 I=1 backend=dense-small gpus=0",
        "E=1 I=-2 backend=dense-small gpus=0", "E=1 I=1 backend= gpus=0",
        "E=1 I=1 backend=dense-small gpus=-1", "E=x I=1 backend=dense-small gpus=0",
        "E=1 I=1 backend=dense-small gpus=0 E=2", "E=1 I=1 backend=dense-small gpus=0 T=1",
        "E=1 I=1 backend=dense-small gpus=1 interface=cpu", "E=1 I=1 dense-small gpus=0",
        "E=99999999999 I=1 backend=dense-small gpus=0"}) {
    EXPECT_THROW(Configuration::FromKey(bad), ArgumentError) << "'" << bad << "'";
  }
  try {
    Configuration::FromKey("E=1 I=1 backend=dense-small gpus=0 T=1");
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("'T'"), std::string::npos) << e.what();
  }
}

TEST(Configuration, GpuInterfaceNamesRoundTrip) {
  for (const GpuInterface i : {GpuInterface::kDevice, GpuInterface::kHostSolve}) {
    GpuInterface back =
        i == GpuInterface::kDevice ? GpuInterface::kHostSolve : GpuInterface::kDevice;
    ASSERT_TRUE(ParseGpuInterface(ToString(i), &back));
    EXPECT_EQ(back, i);
  }
  GpuInterface unchanged = GpuInterface::kDevice;
  EXPECT_FALSE(ParseGpuInterface("host", &unchanged));
  EXPECT_EQ(unchanged, GpuInterface::kDevice);
}

TEST(Configuration, LabelIsTheKeyForPeople) {
  Configuration c;
  c.explicit_threads = 2;
  c.backend = "terminal=dense-blis,structural=dense-small";
  EXPECT_EQ(c.Label(), "E=2 I=1 terminal=dense-blis,structural=dense-small");
  c.gpu_interface = GpuInterface::kHostSolve;  // no GPUs: the interface does not matter
  EXPECT_EQ(c.Label(), "E=2 I=1 terminal=dense-blis,structural=dense-small");
  c.gpus = 1;
  EXPECT_EQ(c.Label(), "E=2 I=1 terminal=dense-blis,structural=dense-small gpus=1 host-solve");
}

}  // namespace
}  // namespace gesim::exec
