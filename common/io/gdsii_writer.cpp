#include "common/io/gdsii_writer.h"

#include <cmath>
#include <ctime>
#include <fstream>
#include <map>

#include "common/core/errors.h"
#include "common/io/atomic_file.h"

namespace lwir::io {
namespace {

enum Record : std::uint16_t {
  kHeader = 0x0002,
  kBeginLibrary = 0x0102,
  kLibraryName = 0x0206,
  kUnits = 0x0305,
  kEndLibrary = 0x0400,
  kBeginStructure = 0x0502,
  kStructureName = 0x0606,
  kEndStructure = 0x0700,
  kBoundary = 0x0800,
  kLayer = 0x0D02,
  kDataType = 0x0E02,
  kXY = 0x1003,
  kEndElement = 0x1100,
};

class RecordWriter {
 public:
  explicit RecordWriter(std::ofstream& out) : out_(out) {}
  void record(Record type, const std::vector<unsigned char>& payload = {}) {
    const std::size_t length = 4 + payload.size();
    put16(static_cast<std::uint16_t>(length));
    put16(type);
    out_.write(reinterpret_cast<const char*>(payload.data()), std::streamsize(payload.size()));
  }
  static void append16(std::vector<unsigned char>& bytes, std::int32_t value) {
    bytes.push_back(static_cast<unsigned char>((value >> 8) & 0xFF));
    bytes.push_back(static_cast<unsigned char>(value & 0xFF));
  }
  static void append32(std::vector<unsigned char>& bytes, std::int32_t value) {
    const auto bits = static_cast<std::uint32_t>(value);
    for (int shift = 24; shift >= 0; shift -= 8)
      bytes.push_back(static_cast<unsigned char>((bits >> shift) & 0xFF));
  }
  static std::vector<unsigned char> text(const std::string& value) {
    std::vector<unsigned char> bytes(value.begin(), value.end());
    if (bytes.size() % 2) bytes.push_back(0);
    return bytes;
  }

 private:
  void put16(std::uint16_t value) {
    const unsigned char bytes[2] = {static_cast<unsigned char>(value >> 8),
                                    static_cast<unsigned char>(value & 0xFF)};
    out_.write(reinterpret_cast<const char*>(bytes), 2);
  }
  std::ofstream& out_;
};

std::vector<unsigned char> timestamps() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  std::vector<unsigned char> bytes;
  for (int copy = 0; copy < 2; ++copy)  // modification and access time
    for (int value :
         {utc.tm_year + 1900, utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec})
      RecordWriter::append16(bytes, value);
  return bytes;
}

}  // namespace

std::array<unsigned char, 8> gdsii_real8(double value) {
  std::array<unsigned char, 8> bytes{};
  if (value == 0) return bytes;
  const bool negative = value < 0;
  double magnitude = std::abs(value);
  int exponent = 0;  // value = mantissa * 16^exponent with 1/16 <= mantissa < 1
  while (magnitude >= 1) {
    magnitude /= 16;
    ++exponent;
  }
  while (magnitude < 1.0 / 16) {
    magnitude *= 16;
    --exponent;
  }
  auto mantissa = static_cast<std::uint64_t>(std::llround(std::ldexp(magnitude, 56)));
  if (mantissa >> 56) {  // rounding carried into a new hex digit
    mantissa >>= 4;
    ++exponent;
  }
  bytes[0] = static_cast<unsigned char>((negative ? 0x80 : 0) | ((exponent + 64) & 0x7F));
  for (int i = 7; i >= 1; --i) {
    bytes[i] = static_cast<unsigned char>(mantissa & 0xFF);
    mantissa >>= 8;
  }
  return bytes;
}

void write_gdsii(const std::string& path, const GdsLayout& layout) {
  AtomicFile atomic(path);
  {
    std::ofstream out(atomic.temporary_path(), std::ios::binary);
    if (!out) throw RuntimeError(path + ": cannot write GDSII file");
    RecordWriter writer(out);
    std::vector<unsigned char> bytes;
    RecordWriter::append16(bytes, 600);
    writer.record(kHeader, bytes);
    writer.record(kBeginLibrary, timestamps());
    writer.record(kLibraryName, RecordWriter::text(layout.library_name));
    bytes.clear();
    for (double unit : {layout.user_unit_in_database, layout.database_unit_m}) {
      const auto real = gdsii_real8(unit);
      bytes.insert(bytes.end(), real.begin(), real.end());
    }
    writer.record(kUnits, bytes);
    writer.record(kBeginStructure, timestamps());
    writer.record(kStructureName, RecordWriter::text(layout.structure_name));
    for (const auto& rectangle : layout.rectangles) {
      writer.record(kBoundary);
      bytes.clear();
      RecordWriter::append16(bytes, layout.layer);
      writer.record(kLayer, bytes);
      bytes.clear();
      RecordWriter::append16(bytes, 0);
      writer.record(kDataType, bytes);
      bytes.clear();
      const std::int32_t xy[] = {rectangle.x0, rectangle.y0, rectangle.x1, rectangle.y0,
                                 rectangle.x1, rectangle.y1, rectangle.x0, rectangle.y1,
                                 rectangle.x0, rectangle.y0};
      for (std::int32_t value : xy) RecordWriter::append32(bytes, value);
      writer.record(kXY, bytes);
      writer.record(kEndElement);
    }
    writer.record(kEndStructure);
    writer.record(kEndLibrary);
    if (!out.flush()) throw RuntimeError(path + ": write failed");
  }
  atomic.commit();
}

std::vector<GdsRectangle> raster_rectangles(const std::vector<std::uint8_t>& raster, int width,
                                            int height) {
  std::vector<GdsRectangle> finished;
  std::map<std::pair<int, int>, int> open_runs;  // (x0, x1) -> first row
  for (int y = 0; y <= height; ++y) {
    std::map<std::pair<int, int>, int> runs;
    if (y < height) {
      const std::uint8_t* row = raster.data() + std::size_t(y) * width;
      for (int x = 0; x < width;) {
        if (!row[x]) {
          ++x;
          continue;
        }
        const int start = x;
        while (x < width && row[x]) ++x;
        const auto key = std::make_pair(start, x);
        const auto previous = open_runs.find(key);
        runs[key] = previous != open_runs.end() ? previous->second : y;
      }
    }
    for (const auto& [key, first_row] : open_runs)
      if (!runs.count(key) || runs[key] != first_row)
        finished.push_back({key.first, first_row, key.second, y});
    open_runs = std::move(runs);
  }
  return finished;
}

}  // namespace lwir::io
