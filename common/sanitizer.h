// DPW_ADDRESS_SANITIZER: defined to 1 when this translation unit is compiled with
// AddressSanitizer, by GCC (__SANITIZE_ADDRESS__) or by clang (__has_feature).
#pragma once

#if defined(__SANITIZE_ADDRESS__)
#define DPW_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DPW_ADDRESS_SANITIZER 1
#endif
#endif
