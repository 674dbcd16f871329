// Output files of `rotor sweep`: unique temporaries, rename, writability checks. See files.hpp.
#include "files.hpp"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <fcntl.h>
#include <unistd.h>

#include <openssl/evp.h>

namespace rotor::cli {

namespace fs = std::filesystem;

namespace {

// Creates (exclusively) and removes a temporary beside `path`: the test that a file can be written there, with
// the errno text when it cannot.
std::string probe(const fs::path& path) {
  const fs::path tmp = temporary_beside(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return std::strerror(errno);
  ::close(fd);
  ::unlink(tmp.c_str());
  return {};
}

}  // namespace

fs::path temporary_beside(const fs::path& path) {
  static std::atomic<unsigned long> counter{0};
  return path.string() + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

void commit_file(const fs::path& tmp, const fs::path& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw std::runtime_error("cannot write " + path.string() + ": " + ec.message());
  }
}

void write_file(const fs::path& path, const std::string& text) {
  const fs::path tmp = temporary_beside(path);
  // POSIX calls rather than a stream: the reason of a failure is errno at the call that failed
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(errno));
  std::size_t done = 0;
  int error = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error = n < 0 ? errno : EIO;
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(error));
  }
  commit_file(tmp, path);
}

std::string file_writable(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return "cannot write " + path.string() + ": it is a folder";
  const std::string why = probe(path);
  return why.empty() ? why : "cannot write " + path.string() + ": " + why;
}

std::string folder_writable(const fs::path& dir) {
  std::error_code ec;
  fs::path at = dir;
  // the nearest existing ancestor (the folder itself if it exists): the one the files or sub-folders go into
  while (!fs::exists(at, ec)) {
    const fs::path up = at.has_parent_path() && at.parent_path() != at ? at.parent_path() : fs::path(".");
    if (up == at) break;
    at = up;
  }
  if (!fs::is_directory(at, ec)) return "cannot write in " + dir.string() + ": " + at.string() + " is not a folder";
  const std::string why = probe(at / "rotor-sweep-probe");
  return why.empty() ? why : "cannot write in " + dir.string() + ": " + why;
}

std::optional<std::string> read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) return std::nullopt;
  return text;
}

std::string sha256_hex(const std::string& text) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (EVP_Digest(text.data(), text.size(), digest, &length, EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("SHA-256 failed (OpenSSL EVP_Digest)");
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < length; ++i) {
    out += hex[digest[i] >> 4];
    out += hex[digest[i] & 15];
  }
  return out;
}

fs::path partial_name(const fs::path& path) {
  fs::path p = path;
  const std::string ext = p.extension().string();
  p.replace_extension();
  return p.string() + ".partial" + ext;
}

}  // namespace rotor::cli
