#pragma once
#include <string>

namespace lwir {

// "<project version>+<git describe --always --dirty>" of the tree the stages were last built
// from, read from code_version.txt beside the executable (written by the build; see
// cmake/CodeVersion.cmake for why it is not compiled in). "<version>+unknown" when absent.
const std::string& code_version();

}  // namespace lwir
