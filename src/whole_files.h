// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: files written whole or not at all, and read only when whole (doc/state_files.md).
   Pure (no LAMMPS): the checksum, the checks that a dump or a restart file is whole, the checked
   atomic write and append, and the manifest of a state's files. The command state_files
   (state_files.cpp) is their LAMMPS side; analysis/isopack_analysis/statefiles.py their Python twin.
------------------------------------------------------------------------- */

#ifndef ISOPACK_WHOLE_FILES_H
#define ISOPACK_WHOLE_FILES_H

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace isopack {

// CRC-32 of zlib and PNG (reflected polynomial 0xEDB88320): Python's zlib.crc32 gives the same number.
inline uint32_t crc32_update(uint32_t crc, const unsigned char *bytes, size_t count)
{
  static const std::vector<uint32_t> table = [] {
    std::vector<uint32_t> entries(256);
    for (uint32_t n = 0; n < 256; ++n) {
      uint32_t c = n;
      for (int bit = 0; bit < 8; ++bit) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      entries[n] = c;
    }
    return entries;
  }();
  crc = ~crc;
  for (size_t i = 0; i < count; ++i) crc = table[(crc ^ bytes[i]) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

struct FileDigest {
  uint64_t size = 0;
  uint32_t crc = 0;
};

inline FileDigest digest_file(const std::string &path)
{
  FileDigest digest;
  FILE *file = std::fopen(path.c_str(), "rb");
  if (!file) return digest;
  std::vector<unsigned char> buffer(1 << 16);
  size_t count;
  while ((count = std::fread(buffer.data(), 1, buffer.size(), file)) > 0) {
    digest.crc = crc32_update(digest.crc, buffer.data(), count);
    digest.size += count;
  }
  std::fclose(file);
  return digest;
}

inline bool read_text(const std::string &path, std::string &text)
{
  std::ifstream file(path, std::ios::binary);
  if (!file) return false;
  std::stringstream content;
  content << file.rdbuf();
  text = content.str();
  return !file.bad();
}

inline std::vector<std::string> split_lines(const std::string &text)
{
  std::vector<std::string> lines;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);) lines.push_back(line);
  return lines;
}

inline size_t count_words(const std::string &line)
{
  std::istringstream stream(line);
  size_t words = 0;
  for (std::string word; stream >> word;) ++words;
  return words;
}

// Empty if the file is one whole snapshot of a LAMMPS text dump (write_dump custom or local): it ends
// in a newline, and after "ITEM: ATOMS ..." or "ITEM: ENTRIES ..." come exactly the count announced
// by "ITEM: NUMBER OF ATOMS|ENTRIES", each with one value per column; else what is wrong.
inline std::string dump_problem(const std::string &path)
{
  std::string text;
  if (!read_text(path, text)) return "cannot be read: " + std::string(std::strerror(errno));
  if (text.empty()) return "is empty";
  if (text.back() != '\n') return "does not end in a newline (torn)";
  const auto lines = split_lines(text);
  long announced = -1;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].rfind("ITEM: NUMBER OF", 0) == 0 && i + 1 < lines.size()) announced = std::atol(lines[i + 1].c_str());
    const bool columns = lines[i].rfind("ITEM: ATOMS", 0) == 0 || lines[i].rfind("ITEM: ENTRIES", 0) == 0;
    if (!columns) continue;
    if (announced < 0) return "has no 'ITEM: NUMBER OF' line before its columns";
    const size_t width = count_words(lines[i]) - 2;
    const size_t rows = lines.size() - i - 1;
    if (rows != static_cast<size_t>(announced))
      return "holds " + std::to_string(rows) + " rows, its header announces " + std::to_string(announced) + " (torn)";
    for (size_t row = i + 1; row < lines.size(); ++row)
      if (count_words(lines[row]) != width)
        return "line " + std::to_string(row + 1) + " has " + std::to_string(count_words(lines[row])) + " fields, expected " +
            std::to_string(width) + " (torn)";
    return "";
  }
  return "has no 'ITEM: ATOMS' or 'ITEM: ENTRIES' line (torn)";
}

// LAMMPS's restart files begin and end with this string and its NUL (lmprestart.h, MAGIC_STRING;
// write_restart.cpp writes it first and, after the last rank's atoms, last: both versions).
inline const char *restart_magic()
{
  return "LammpS RestartT";
}

// Empty if `text` is a whole restart file: a file cut short (a kill, a full disk) lacks the end.
inline std::string restart_text_problem(const std::string &text)
{
  const std::string magic(restart_magic(), std::strlen(restart_magic()) + 1);
  if (text.compare(0, magic.size() - 1, restart_magic()) != 0) return "is not a LAMMPS restart file (torn)";
  if (text.size() < 2 * magic.size() || text.compare(text.size() - magic.size(), magic.size(), magic) != 0)
    return "does not end in LAMMPS's restart magic string (torn)";
  return "";
}

inline std::string restart_problem(const std::string &path)
{
  std::string text;
  if (!read_text(path, text)) return "cannot be read: " + std::string(std::strerror(errno));
  return restart_text_problem(text);
}

// The time step a restart file was written at, from its header (write_restart.cpp, header(), both
// versions): after the magic string, the endian flag and the format revision come the records
// VERSION (a string), four sizes (ints), UNITS (a string) and NTIMESTEP (a bigint); each record is an
// int flag, then an int length and that many chars for a string. -1 if the header is not of that form.
inline long long restart_timestep(const std::string &text)
{
  size_t at = std::strlen(restart_magic()) + 1 + 2 * sizeof(int);
  auto take = [&](void *value, size_t size) {
    if (at + size > text.size()) return false;
    std::memcpy(value, text.data() + at, size);
    at += size;
    return true;
  };
  auto skip_string = [&]() {
    int flag = 0, length = 0;
    if (!take(&flag, sizeof flag) || !take(&length, sizeof length) || length < 1 || length > 4096) return false;
    at += static_cast<size_t>(length);
    return at <= text.size();
  };
  int flag = 0, value = 0;
  if (!skip_string()) return -1;
  for (int size_record = 0; size_record < 4; ++size_record)
    if (!take(&flag, sizeof flag) || !take(&value, sizeof value)) return -1;
  int64_t step = -1;
  if (!skip_string() || !take(&flag, sizeof flag) || !take(&step, sizeof step)) return -1;
  return step;
}

// The checkpoint of a stage (fix checkpoint, relax.lmp): its step if it is a whole restart file whose
// header reads, else -1 and what is wrong in `problem` (empty if there is none).
inline long long checkpoint_step(const std::string &stem, std::string &problem)
{
  const std::string path = stem + ".checkpoint";
  problem.clear();
  struct stat present {};
  if (stat(path.c_str(), &present) != 0) return -1;
  std::string text;
  problem = read_text(path, text) ? restart_text_problem(text) : "cannot be read";
  const long long step = problem.empty() ? restart_timestep(text) : -1;
  if (problem.empty() && step < 0) problem = "has a restart header this version does not read";
  if (!problem.empty()) problem = path + " " + problem;
  return step;
}

inline std::string system_error(const std::string &what, const std::string &path)
{
  return what + " " + path + ": " + std::strerror(errno);
}

// Writes and flushes to the kernel and the disk, checking every step (fclose's own flush included).
inline std::string write_checked(FILE *file, const std::string &path, const std::string &text)
{
  if (!file) return system_error("cannot open", path);
  bool written = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  written = written && std::fflush(file) == 0 && fsync(fileno(file)) == 0;
  const std::string problem = written ? "" : system_error("cannot write", path);
  if (std::fclose(file) != 0 && problem.empty()) return system_error("cannot write", path);
  return problem;
}

// Flushes to the disk a file another writer has closed (LAMMPS's WriteRestart).
inline std::string sync_file(const std::string &path)
{
  const int handle = open(path.c_str(), O_RDONLY);
  if (handle < 0) return system_error("cannot open", path);
  const bool synced = fsync(handle) == 0;
  close(handle);
  return synced ? "" : system_error("cannot write", path);
}

inline void sync_directory_of(const std::string &path)
{
  const auto slash = path.find_last_of('/');
  const std::string directory = slash == std::string::npos ? "." : path.substr(0, slash == 0 ? 1 : slash);
  const int handle = open(directory.c_str(), O_RDONLY);
  if (handle >= 0) {
    fsync(handle);
    close(handle);
  }
}

// The file holds `text` whole or is left as it was: written aside, read back, renamed over it.
inline std::string write_whole(const std::string &path, const std::string &text)
{
  const std::string aside = path + ".tmp";
  std::string problem = write_checked(std::fopen(aside.c_str(), "wb"), aside, text);
  std::string back;
  if (problem.empty() && (!read_text(aside, back) || back != text)) problem = "cannot read back " + aside + " as written";
  if (problem.empty() && std::rename(aside.c_str(), path.c_str()) != 0) problem = system_error("cannot rename " + aside + " to", path);
  if (!problem.empty()) {
    std::remove(aside.c_str());
    return problem;
  }
  sync_directory_of(path);
  return "";
}

// Appends `text` whole, or truncates the file back to its former length: no torn line is left.
inline std::string append_whole(const std::string &path, const std::string &text)
{
  struct stat before {};
  const off_t length = stat(path.c_str(), &before) == 0 ? before.st_size : 0;
  const std::string problem = write_checked(std::fopen(path.c_str(), "ab"), path, text);
  if (!problem.empty() && truncate(path.c_str(), length) != 0) return problem + "; cannot restore its length";
  return problem;
}

// The files of a recorded state (lammps-inputs/record_files.lmp), and their manifest <stem>.check:
// one line per file, "<suffix> <bytes> <crc32 in hex>", written before the state's row.
inline std::vector<std::string> state_file_suffixes()
{
  return {"restart", "grains", "contacts"};
}

inline std::string state_file_problem(const std::string &stem, const std::string &suffix)
{
  const std::string path = stem + "." + suffix;
  const std::string problem = suffix == "restart" ? restart_problem(path) : dump_problem(path);
  return problem.empty() ? "" : path + " " + problem;
}

inline std::string manifest_line(const std::string &suffix, const FileDigest &digest)
{
  char crc[16];
  std::snprintf(crc, sizeof crc, "%08x", static_cast<unsigned>(digest.crc));
  return suffix + " " + std::to_string(digest.size) + " " + crc + "\n";
}

// Empty if <stem>.check is absent (a state written before manifests existed) or lists <stem>.<suffix>
// with its present size and checksum; else what is wrong, naming the file.
inline std::string manifest_problem(const std::string &stem, const std::string &suffix)
{
  std::string manifest;
  if (!read_text(stem + ".check", manifest)) return "";
  const std::string expected = manifest_line(suffix, digest_file(stem + "." + suffix));
  for (const auto &line : split_lines(manifest))
    if (line + "\n" == expected) return "";
  return stem + "." + suffix + " differs from its size and checksum in " + stem + ".check (corrupt)";
}

// Empty if the state's restart and each of its dumps that is present are whole and as its manifest
// lists; else what is wrong, naming the file. A dump may be missing (deleted to save space: the
// restart is what a resumed deck reads).
inline std::string state_problem(const std::string &stem)
{
  for (const auto &suffix : state_file_suffixes()) {
    struct stat present {};
    if (suffix != "restart" && stat((stem + "." + suffix).c_str(), &present) != 0) continue;
    std::string problem = state_file_problem(stem, suffix);
    if (problem.empty()) problem = manifest_problem(stem, suffix);
    if (!problem.empty()) return problem;
  }
  return "";
}

inline std::string manifest_text(const std::string &stem)
{
  std::string text;
  for (const auto &suffix : state_file_suffixes()) text += manifest_line(suffix, digest_file(stem + "." + suffix));
  return text;
}

inline std::vector<std::string> split_fields(const std::string &line)
{
  std::vector<std::string> fields;
  std::istringstream stream(line);
  for (std::string field; std::getline(stream, field, '\t');) fields.push_back(field);
  return fields;
}

// Empty if the row file holds one whole line of `fields` tab-separated fields (fields 0: any number).
inline std::string row_problem(const std::string &path, size_t fields)
{
  std::string text;
  if (!read_text(path, text)) return path + " cannot be read";
  if (text.empty() || text.back() != '\n') return path + " does not end in a newline (torn)";
  if (text.find('\n') != text.size() - 1) return path + " holds more than one line";
  const size_t found = static_cast<size_t>(std::count(text.begin(), text.end(), '\t')) + 1;
  if (fields && found != fields)
    return path + " has " + std::to_string(found) + " fields, expected " + std::to_string(fields) + " (torn)";
  return "";
}

}    // namespace isopack

#endif
