#include <smc/elf_check.h>

#include <elf.h>

#include <bit>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <system_error>

#include <smc/base/error.h>

namespace smc {

namespace {

// The ELF class and byte order of this program.
constexpr unsigned char kHostClass = sizeof(void*) == 8 ? ELFCLASS64 : ELFCLASS32;
constexpr unsigned char host_data() {
  return std::endian::native == std::endian::little ? ELFDATA2LSB : ELFDATA2MSB;
}

#if defined(__x86_64__)
constexpr unsigned kHostMachine = EM_X86_64;
#elif defined(__aarch64__)
constexpr unsigned kHostMachine = EM_AARCH64;
#elif defined(__i386__)
constexpr unsigned kHostMachine = EM_386;
#elif defined(__arm__)
constexpr unsigned kHostMachine = EM_ARM;
#elif defined(__powerpc64__)
constexpr unsigned kHostMachine = EM_PPC64;
#elif defined(__riscv)
constexpr unsigned kHostMachine = EM_RISCV;
#elif defined(__s390x__)
constexpr unsigned kHostMachine = EM_S390;
#else
constexpr unsigned kHostMachine = EM_NONE;  // Unknown: the machine field is not compared.
#endif

// [offset, offset + count * size) lies within [0, limit), without overflow.
bool inside(std::uint64_t offset, std::uint64_t count, std::uint64_t size, std::uint64_t limit) {
  if (count != 0 && size > std::numeric_limits<std::uint64_t>::max() / count) return false;
  const std::uint64_t bytes = count * size;
  return offset <= limit && bytes <= limit - offset;
}

template <typename T>
std::optional<T> read_at(std::span<const unsigned char> image, std::uint64_t offset) {
  if (!inside(offset, 1, sizeof(T), image.size())) return std::nullopt;
  T value;
  std::memcpy(&value, image.data() + offset, sizeof(T));
  return value;
}

std::string bytes(std::uint64_t n) {
  return std::to_string(n) + " bytes";
}

template <typename Ehdr, typename Phdr, typename Shdr>
std::string check_tables(std::span<const unsigned char> image, std::uint64_t file_size) {
  const Ehdr eh = *read_at<Ehdr>(image, 0);
  if (eh.e_type != ET_DYN) {
    return eh.e_type == ET_EXEC ? "it is an executable, not a shared library"
           : eh.e_type == ET_REL
               ? "it is an object file (.o), not a shared library: link it with "
                 "smc_add_plant_plugin"
               : "its ELF type is " + std::to_string(eh.e_type) + ", not a shared object";
  }
  if (kHostMachine != EM_NONE && eh.e_machine != kHostMachine) {
    return "it is built for another processor (ELF machine " + std::to_string(eh.e_machine) +
           ", this machine is " + std::to_string(kHostMachine) + ")";
  }
  if (eh.e_ehsize < sizeof(Ehdr)) return "its ELF header size field is too small";
  if (eh.e_phnum == 0 || eh.e_phentsize != sizeof(Phdr)) {
    return "it has no valid program header table";
  }
  if (!inside(eh.e_phoff, eh.e_phnum, sizeof(Phdr), file_size)) {
    return "its program header table (at byte " + std::to_string(eh.e_phoff) +
           ") lies past the end of the file (" + bytes(file_size) + "): the file is truncated";
  }
  bool dynamic = false;
  for (std::uint64_t i = 0; i < eh.e_phnum; ++i) {
    const auto ph = read_at<Phdr>(image, eh.e_phoff + i * sizeof(Phdr));
    if (!ph) return "its program header table could not be read";
    if (ph->p_type == PT_DYNAMIC) dynamic = true;
    if (!inside(ph->p_offset, 1, ph->p_filesz, file_size)) {
      return "segment " + std::to_string(i) + " needs bytes " + std::to_string(ph->p_offset) +
             " to " + std::to_string(ph->p_offset + ph->p_filesz) + " but the file has " +
             bytes(file_size) + ": the file is truncated";
    }
  }
  if (!dynamic) return "it has no dynamic segment, so it is not a loadable shared library";
  if (eh.e_shnum != 0 || eh.e_shoff != 0) {
    if (eh.e_shentsize != sizeof(Shdr)) return "its section header entries have a wrong size";
    if (!inside(eh.e_shoff, eh.e_shnum, sizeof(Shdr), file_size)) {
      return "its section header table (at byte " + std::to_string(eh.e_shoff) +
             ") lies past the end of the file (" + bytes(file_size) + "): the file is truncated";
    }
    for (std::uint64_t i = 0; i < eh.e_shnum; ++i) {
      const auto sh = read_at<Shdr>(image, eh.e_shoff + i * sizeof(Shdr));
      if (!sh) return "its section header table could not be read";
      if (sh->sh_type == SHT_NOBITS) continue;
      if (!inside(sh->sh_offset, 1, sh->sh_size, file_size)) {
        return "section " + std::to_string(i) + " needs bytes " + std::to_string(sh->sh_offset) +
               " to " + std::to_string(sh->sh_offset + sh->sh_size) + " but the file has " +
               bytes(file_size) + ": the file is truncated";
      }
    }
  }
  return {};
}

}  // namespace

std::string elf_shared_object_problem(std::span<const unsigned char> image,
                                      std::uint64_t file_size) {
  if (image.size() > file_size) return "the image is larger than the file";
  if (image.size() < EI_NIDENT || std::memcmp(image.data(), ELFMAG, SELFMAG) != 0) {
    return "it is not an ELF file (no ELF magic number at its start)";
  }
  const unsigned char cls = image[EI_CLASS];
  if (cls != ELFCLASS32 && cls != ELFCLASS64) return "its ELF class is invalid";
  if (cls != kHostClass) {
    return std::string("it is a ") + (cls == ELFCLASS64 ? "64" : "32") +
           "-bit library, but this program is " + (kHostClass == ELFCLASS64 ? "64" : "32") + "-bit";
  }
  if (image[EI_DATA] != host_data()) return "its byte order is not this machine's";
  if (image[EI_VERSION] != EV_CURRENT) return "its ELF version is invalid";
  if (kHostClass == ELFCLASS64) {
    if (image.size() < sizeof(Elf64_Ehdr)) return "its ELF header is incomplete: truncated";
    return check_tables<Elf64_Ehdr, Elf64_Phdr, Elf64_Shdr>(image, file_size);
  }
  if (image.size() < sizeof(Elf32_Ehdr)) return "its ELF header is incomplete: truncated";
  return check_tables<Elf32_Ehdr, Elf32_Phdr, Elf32_Shdr>(image, file_size);
}

void check_shared_object_file(const std::filesystem::path& path, std::uint64_t max_bytes) {
  namespace fs = std::filesystem;
  const std::string name = "'" + path.string() + "'";
  const std::string fix = "; give the path of a plant plugin built with smc_add_plant_plugin";
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) {
    throw PluginError(PluginError::Kind::kNotFound, "no plugin file " + name + fix);
  }
  if (!fs::is_regular_file(status)) {
    throw PluginError(PluginError::Kind::kNotALibrary,
                      name + " is not a regular file (a folder, device or pipe)" + fix);
  }
  const std::uint64_t size = fs::file_size(path, ec);
  if (ec) {
    throw PluginError(PluginError::Kind::kNotALibrary,
                      "cannot read the size of " + name + ": " + ec.message());
  }
  if (size > max_bytes) {
    throw PluginError(PluginError::Kind::kNotALibrary,
                      name + " is " + std::to_string(size) + " bytes, more than a plant plugin " +
                          "may be (" + std::to_string(max_bytes) + ")" + fix);
  }
  std::ifstream in(path, std::ios::binary);
  std::string contents(static_cast<std::size_t>(size), '\0');
  if (!in || !in.read(contents.data(), static_cast<std::streamsize>(size))) {
    throw PluginError(PluginError::Kind::kNotALibrary, "cannot read " + name + fix);
  }
  const std::string problem = elf_shared_object_problem(
      {reinterpret_cast<const unsigned char*>(contents.data()), contents.size()}, size);
  if (!problem.empty()) {
    throw PluginError(PluginError::Kind::kNotALibrary,
                      name + " is not a complete shared library of this machine: " + problem +
                          "; rebuild it (smc_add_plant_plugin) or copy it again");
  }
}

}  // namespace smc
