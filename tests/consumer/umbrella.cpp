// Compiled against the installed package only: every public header, through the umbrella
// header, must find what it includes in the installed tree.
#include <cstdio>
#include <hrimpact/hrimpact.hpp>

int main() {
  std::printf("hrimpact %s\n", hrimpact::kVersion);
  return 0;
}
