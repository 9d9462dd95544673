// Writes the modelDescription.xml of the component linked with it (one program per FMU,
// built from the same binding as the FMU's library, so the two cannot disagree).
#include <cstdio>
#include <exception>
#include <fstream>

#include "component.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTPUT.xml\n", argv[0]);
    return 2;
  }
  try {
    auto component = lifeline::sdk::make_component();
    std::ofstream out(argv[1], std::ios::binary);
    out << lifeline::sdk::model_description_xml(*component);
    if (!out) {
      std::fprintf(stderr, "%s: cannot write %s\n", argv[0], argv[1]);
      return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
    return 1;
  }
  return 0;
}
