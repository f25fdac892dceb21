#pragma once
// What every run driver does with its output folder.
#include <mpi.h>

#include <filesystem>

namespace hibmpm {

/// The resolved case written next to the results (used by --resume).
inline constexpr const char* kCaseCopyName = "case.toml";

/// Creates the output folder and proves it writable before any work is done
/// (InputError otherwise, on every rank). Collective.
void prepare_output_dir(const std::filesystem::path& dir, MPI_Comm comm);

}  // namespace hibmpm
