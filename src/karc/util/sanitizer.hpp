// Whether this build runs under a sanitizer (KARC_SANITIZE, docs/hardening.md): ASan and
// TSan reserve terabytes of shadow address space and run karc several times slower.
#pragma once

namespace karc {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kSanitizerBuild = true;
#else
inline constexpr bool kSanitizerBuild = false;
#endif

} // namespace karc
