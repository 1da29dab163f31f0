#pragma once
/// @file
/// PCD files (format v0.7, PCL's) read by the project: the header parsed and checked, then
/// the data (ascii, binary, binary_compressed) read into memory bounded by the file's size.
/// PCL's own reader is not used for input: it crashes on some malformed headers, allocates
/// what a header declares before it looks at the file's size, and over-reads a malformed
/// compressed block (issue 18; fuzzing found all three).
#include <cstdint>
#include <string>
#include <vector>

namespace graspga {

struct PcdField {
  std::string name;
  int size = 4;     ///< bytes per value: 1, 2, 4 or 8
  char type = 'F';  ///< I (signed), U (unsigned) or F (float: size 4 or 8)
  int count = 1;    ///< values per point
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::uint64_t width = 0, height = 0, points = 0;
  std::string data;                ///< ascii, binary or binary_compressed
  std::uint64_t header_bytes = 0;  ///< where the data starts
  std::uint64_t point_step = 0;    ///< bytes per point
  std::uint64_t file_bytes = 0;
  /// binary_compressed: the two sizes that follow the header.
  std::uint64_t compressed_bytes = 0, uncompressed_bytes = 0;
  /// VIEWPOINT tx ty tz qw qx qy qz: the sensor's pose in the frame of the points (PCL's
  /// convention); absent in files before v0.7 that leave the line out.
  bool has_viewpoint = false;
  double viewpoint[7] = {0, 0, 0, 1, 0, 0, 0};
};

/// Reads and checks `path`'s header: every line known and in order, FIELDS/SIZE/TYPE/COUNT of
/// one length with valid sizes and types, WIDTH x HEIGHT = POINTS, and the data the header
/// implies against the file's size (binary: points x point_step bytes; binary_compressed: its
/// two sizes against the file and each other; ascii: at least two bytes per value).
/// @throws Error(kBadInput) naming the file, the line or field, what was expected and found.
PcdHeader check_pcd_header(const std::string& path);

/// The points of a checked file, point-major (`points x point_step` bytes, the fields in
/// header order, each value little-endian as in the file; ascii values converted to their
/// declared type). binary_compressed is unpacked with the project's bounds-checked LZF
/// decoder. @throws Error(kBadInput) naming the file: truncated or malformed data, an ascii
/// value that is not a number of its field's type.
std::vector<std::uint8_t> read_pcd_data(const std::string& path, const PcdHeader& header);

}  // namespace graspga
