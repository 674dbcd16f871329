// The files of `rotor sweep` (sweep.cpp, plot.cpp): every one written through a temporary beside it and a rename,
// so a reader never sees a partial file and two sweeps writing the same place never share a temporary; and the
// check, before any point is computed, that each output can be written.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace rotor::cli {

/// A temporary name beside `path`, unique among processes and within this one: NAME.tmp.PID.COUNTER.
std::filesystem::path temporary_beside(const std::filesystem::path& path);

/// Renames the finished temporary `tmp` to `path`; on failure removes `tmp` and throws std::runtime_error
/// "cannot write PATH: REASON".
void commit_file(const std::filesystem::path& tmp, const std::filesystem::path& path);

/// Writes `text` to `path` through temporary_beside(path) and commit_file; throws std::runtime_error
/// "cannot write PATH: REASON".
void write_file(const std::filesystem::path& path, const std::string& text);

/// Empty if `path` can be written by write_file (a temporary can be created and removed in its folder, and
/// `path` is not a folder), otherwise why not: "cannot write PATH: REASON". Leaves nothing behind.
std::string file_writable(const std::filesystem::path& path);

/// Empty if files can be written in the folder `dir`, or, when it does not exist yet, if it can be created
/// (its nearest existing ancestor is a folder a file can be created in), otherwise "cannot write in DIR: REASON".
/// Creates nothing that stays.
std::string folder_writable(const std::filesystem::path& dir);

/// The whole file as text, or nullopt when it does not exist or cannot be read.
std::optional<std::string> read_text(const std::filesystem::path& path);

/// The SHA-256 of `text` as 64 lower-case hex digits (OpenSSL): the fingerprint of a model file in the resume
/// state of an interrupted sweep.
std::string sha256_hex(const std::string& text);

/// PATH with ".partial" before its extension: sweep.csv -> sweep.partial.csv, out -> out.partial. The name of
/// the finished points of an interrupted sweep, never the complete result's own name.
std::filesystem::path partial_name(const std::filesystem::path& path);

}  // namespace rotor::cli
