// libFuzzer target: the problem-file reader (docs/hardening.md). Any input either loads
// or is refused with an InputError; what loads writes out and reads back unchanged.
#include "karc/io/error.hpp"
#include "karc/io/instance.hpp"

#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, size_t size) {
  const std::string text(reinterpret_cast<const char *>(data), size);
  try {
    const karc::Instance inst = karc::parseInstance(text, "fuzz.yaml");
    const std::string yaml = karc::instanceToYaml(inst);
    if (karc::instanceToYaml(karc::parseInstance(yaml, "written.yaml")) != yaml)
      std::abort(); // writing and reading back must change nothing
  } catch (const karc::InputError &) {
  }
  return 0;
}
