// Preloaded into sanitizer test runs (LD_PRELOAD): dlclose does nothing, so the Vulkan loader's driver
// and layers, and Mesa's GL driver, stay mapped until the process ends. LeakSanitizer looks at exit;
// an unloaded library's allocations would show as leaks of "<unknown module>", where a suppression
// (tests/sanitize/lsan.supp) cannot name them. The libraries' own symbols are not touched.
extern "C" __attribute__((visibility("default"))) int dlclose(void*) { return 0; }
