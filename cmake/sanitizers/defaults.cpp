// Linked into every fuzzymotion program and test in the sanitizer build
// (FZM_SANITIZE=ON) only: the sanitizers' defaults, so a test, a program a
// test starts and a program run by hand all check the same way, whatever
// the environment says (ASAN_OPTIONS etc. still add to these).

// Debian's libfastrtps 2.9.1 itself deletes its StatisticsReaderImpl through
// an RTPSReader pointer of another size when a participant is destroyed
// (inside the library, not project code). Leak checking stays on.
extern "C" const char* __asan_default_options() {
  return "new_delete_type_mismatch=0:detect_leaks=1";
}

// Libraries that keep allocations for the life of the process on purpose.
// Fontconfig, under Cairo's text (figures, fzm plot, fzm fuzzy plot), caches
// its configuration and font lists until exit.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libfontconfig.so\n";
}

extern "C" const char* __ubsan_default_options() {
  return "print_stacktrace=1:halt_on_error=1";
}
