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
// its configuration and font lists until exit. OpenSSL's libcrypto: no
// project code calls it (nothing includes <openssl/...>); Fast DDS 2.9.1's
// security plugins do, and when a remote participant's certificate fails
// to verify ("unable to get local issuer certificate": an identity of
// another CA, an expired one) they leave its X509 objects behind
// (SecureSystem.ParticipantsWithoutAnIdentityOfTheCaSeeNothing and
// ExpiredAndForeignCertificatesAreRefusedAndLogged: 1-2 KB direct per
// process, every stack ending in libcrypto, whose frames do not unwind).
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libfontconfig.so\n"
         "leak:libcrypto.so\n";
}

extern "C" const char* __ubsan_default_options() {
  return "print_stacktrace=1:halt_on_error=1";
}
