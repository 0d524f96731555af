#pragma once

namespace lwir {

// `<project version>+<git describe --always --dirty>` of the tree the binary was built from.
const char* code_version();

}  // namespace lwir
