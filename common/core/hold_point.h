#pragma once
// Test hold points: a place in a long computation where a test can stop the process and act on
// it in a known state (kill -9 after a checkpoint), whatever the machine's speed. When the
// environment variable names a file, the process creates that file and waits until the test
// removes it (or kills the process); otherwise it does nothing. Each variable holds once per
// process.
namespace lwir {

// `variable`: the environment variable, e.g. "LWIR_HOLD_AFTER_CHECKPOINT".
void hold_point(const char* variable);

}  // namespace lwir
