#include "io/npy.hpp"

#include "io/json_file.hpp"
#include "io/text.hpp"

#include <array>
#include <bit>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace trackdyn::io {

namespace {

constexpr std::size_t npy_header_bytes = 128;  // magic (6) + version (2) + length (2) + dictionary
constexpr std::array<unsigned char, 8> npy_magic{0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0};

/// The 128-byte header of a (rows, columns) '<f8' array: the dictionary padded with blanks and
/// ended by '\n' (NEP 1: the data start at a multiple of 64 bytes).
std::array<char, npy_header_bytes> npy_header(std::uint64_t rows, std::size_t columns) {
  const std::string dict = "{'descr': '<f8', 'fortran_order': False, 'shape': (" + std::to_string(rows) +
                           ", " + std::to_string(columns) + "), }";
  std::array<char, npy_header_bytes> h{};
  std::memcpy(h.data(), npy_magic.data(), npy_magic.size());
  const std::size_t length = npy_header_bytes - 10;
  h[8] = static_cast<char>(length & 0xff);
  h[9] = static_cast<char>(length >> 8);
  if (dict.size() + 1 > length) throw std::logic_error("npy header: shape too long");
  std::memset(h.data() + 10, ' ', length);
  std::memcpy(h.data() + 10, dict.data(), dict.size());
  h[npy_header_bytes - 1] = '\n';
  return h;
}

/// Little-endian bytes of v (used on big-endian hosts only: clang sees it unused elsewhere).
[[maybe_unused]] void npy_store_le(double v, unsigned char* out) {
  auto bits = std::bit_cast<std::uint64_t>(v);
  for (int b = 0; b < 8; ++b) {
    out[b] = static_cast<unsigned char>(bits & 0xff);
    bits >>= 8;
  }
}

double npy_load_le(const unsigned char* in) {
  std::uint64_t bits = 0;
  for (int b = 7; b >= 0; --b) bits = (bits << 8) | in[b];
  return std::bit_cast<double>(bits);
}

/// FILE.json, the sidecar of FILE.
std::filesystem::path npy_sidecar(const std::filesystem::path& file) { return file.string() + ".json"; }

/// `file`, its old sidecar removed: the sidecar is written last, so it exists only beside a whole file.
const std::filesystem::path& without_old_sidecar(const std::filesystem::path& file) {
  std::error_code ec;
  std::filesystem::remove(npy_sidecar(file), ec);
  return file;
}

}  // namespace

NpyWriter::NpyWriter(const std::filesystem::path& file, const std::vector<std::string>& columns)
    : columns_(columns), file_(without_old_sidecar(file)) {
  const auto h = npy_header(0, columns_.size());
  file_.write(h.data(), h.size());
}

void NpyWriter::row(std::span<const double> values) {
  if (values.size() != columns_.size())
    throw std::logic_error("NpyWriter: a row of " + std::to_string(values.size()) + " values for " +
                           std::to_string(columns_.size()) + " columns of " + file_.path().string());
  const std::size_t bytes = 8 * values.size();
  auto* out = reinterpret_cast<unsigned char*>(file_.reserve(bytes));
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(out, values.data(), bytes);
  } else {
    for (std::size_t i = 0; i < values.size(); ++i) npy_store_le(values[i], out + 8 * i);
  }
  file_.commit(bytes);
  ++rows_;
}

void NpyWriter::close() {
  if (!file_.is_open()) return;
  const auto h = npy_header(rows_, columns_.size());
  file_.close_rewriting_start(h.data(), h.size());
  nlohmann::json units = nlohmann::json::array();
  for (const auto& c : columns_) units.push_back(column_unit(c));
  write_json(npy_sidecar(file_.path()), {{"format", "npy 1.0"},
                                         {"dtype", "<f8"},
                                         {"shape", {rows_, columns_.size()}},
                                         {"columns", columns_},
                                         {"units", units}});
}

NpyTable read_npy(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + file.string() + ": the file could not be opened");
  auto fail = [&](const std::string& what) -> std::runtime_error {
    return std::runtime_error(file.string() + ": not a .npy file trackdyn reads: " + what);
  };
  std::array<unsigned char, 10> start{};
  if (!in.read(reinterpret_cast<char*>(start.data()), start.size())) throw fail("shorter than its header");
  if (std::memcmp(start.data(), npy_magic.data(), 6) != 0) throw fail("no \\x93NUMPY magic");
  if (start[6] != 1 || start[7] != 0) throw fail("format version is not 1.0");
  const std::size_t length = start[8] | (std::size_t{start[9]} << 8);
  std::string dict(length, '\0');
  if (!in.read(dict.data(), static_cast<std::streamsize>(length))) throw fail("header cut short");
  if (dict.find("'descr': '<f8'") == std::string::npos) throw fail("dtype is not '<f8'");
  if (dict.find("'fortran_order': False") == std::string::npos) throw fail("not in C order");
  const auto shape = dict.find("'shape': (");
  if (shape == std::string::npos) throw fail("no shape");
  NpyTable t;
  const auto cells = split(dict.substr(shape + 10, dict.find(')', shape) - shape - 10), ',');
  if (cells.size() != 2) throw fail("the shape is not (rows, columns)");
  t.rows = std::stoull(trim(cells[0]));
  t.columns = std::stoull(trim(cells[1]));
  std::vector<unsigned char> bytes(8 * t.rows * t.columns);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size())))
    throw fail("fewer data than the shape says");
  t.data.resize(t.rows * t.columns);
  for (std::size_t i = 0; i < t.data.size(); ++i) t.data[i] = npy_load_le(bytes.data() + 8 * i);
  return t;
}

std::string column_unit(const std::string& column) {
  // Longest suffix first: "_m_per_s2" before "_m_per_s" before "_m".
  static const std::array<std::pair<const char*, const char*>, 12> units{{{"_rad_per_s2", "rad/s^2"},
                                                                          {"_m_per_s2", "m/s^2"},
                                                                          {"_rad_per_s", "rad/s"},
                                                                          {"_m_per_s", "m/s"},
                                                                          {"_Ns_per_m2", "N s/m^2"},
                                                                          {"_N_per_m2", "N/m^2"},
                                                                          {"_N_per_m", "N/m"},
                                                                          {"_rad", "rad"},
                                                                          {"_Hz", "Hz"},
                                                                          {"_m", "m"},
                                                                          {"_N", "N"},
                                                                          {"_s", "s"}}};
  for (const auto& [suffix, unit] : units) {
    const std::size_t n = std::strlen(suffix);
    if (column.size() >= n && column.compare(column.size() - n, n, suffix) == 0) return unit;
  }
  return "-";
}

}  // namespace trackdyn::io
