#pragma once
/// @file elf_check.h
/// Structural check of a shared library before the dynamic loader maps it. dlopen() trusts the
/// file: a truncated or corrupt library can kill the process (SIGBUS, SIGSEGV) inside the
/// loader, where no error can be reported. This check reads the ELF headers with ordinary file
/// I/O and refuses anything that the loader could not map whole.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace smc {

/// Checks an in-memory image of a file: ELF magic, this machine's class (32/64-bit), byte
/// order and architecture, type ET_DYN (a shared object), a program header table and a
/// section header table inside the image, every segment's and every section's file bytes
/// inside the image, and a PT_DYNAMIC segment.
/// @param file_size the size of the whole file (the image may be just its beginning; regions
///        past the image but inside the file are not read).
/// @returns an empty string when the image is acceptable, otherwise what is wrong with it
///          (one sentence, without the file name).
std::string elf_shared_object_problem(std::span<const unsigned char> image,
                                      std::uint64_t file_size);

/// Checks the file at `path`: a regular file (not a folder, FIFO or device) of at most
/// `max_bytes`, then elf_shared_object_problem() on its contents.
/// @throws PluginError of kind kNotALibrary naming the file, what is wrong and the fix.
void check_shared_object_file(const std::filesystem::path& path,
                              std::uint64_t max_bytes = 512ull << 20);

}  // namespace smc
