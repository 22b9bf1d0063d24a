// Leaks inside third-party libraries that LeakSanitizer would report in the sanitizer build
// (HERD_SANITIZE); without LeakSanitizer nothing calls this function.
// - OpenImageIO 2.4's PNG reader, on a truncated file, builds an error string and then libpng
//   longjmps past its destructor (the corrupt-file test does exactly that).
extern "C" const char* __lsan_default_suppressions() {
  return "leak:PNGInput::PngReadCallback\n"
         "leak:ImageInput::geterror\n";
}
