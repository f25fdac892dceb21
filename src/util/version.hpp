#pragma once
// Version and git commit of this build (written into results and summaries).

namespace hibmpm {
const char* git_commit();
const char* version();
}  // namespace hibmpm
