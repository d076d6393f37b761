// Debian's ITK 5.2 headers were configured with GCC: itk_compiler_detection.h stops with
// "Unsupported compiler" under clang. The sanitizer and fuzzer build (clang) force-includes
// this file (-include), which reads that header once as GCC 12 would, then restores clang's
// macros. Only the compiler-feature macros of ITK are affected.
#if defined(__cplusplus) && defined(__clang__) && __has_include("itk_compiler_detection.h")
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wbuiltin-macro-redefined"
#pragma push_macro("__clang__")
#pragma push_macro("__GNUC__")
#pragma push_macro("__GNUC_MINOR__")
#undef __clang__
#undef __GNUC__
#undef __GNUC_MINOR__
#define __GNUC__ 12
#define __GNUC_MINOR__ 2
#include "itk_compiler_detection.h"
#pragma pop_macro("__GNUC_MINOR__")
#pragma pop_macro("__GNUC__")
#pragma pop_macro("__clang__")
#pragma clang diagnostic pop
#endif
