#pragma once
/// OpenSim storage files (.sto, docs/interop.md §Storage files): a header of `key=value` lines
/// (the first line may be the table's name) ending in `endheader`, then a line of column labels,
/// "time" first, then one row of numbers per sample. OpenSim writes tab-separated columns padded
/// with spaces; the reader accepts any whitespace between numbers and tabs between labels.
///
/// Units are the file's: `in_degrees` says whether rotational columns are in degrees
/// (`inDegrees=yes`) or radians (`no`); this header converts nothing.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "eyesim/engine/errors.hpp"

namespace eyesim {

/// One storage table. Invariant (checked by the reader, assumed by the writer and helpers):
/// labels[0] == "time", every row has labels.size() values, row[0] strictly increases.
struct StorageTable {
  std::string name;               ///< first header line ("controls", "states"); may be empty
  bool in_degrees = false;        ///< header `inDegrees`
  std::vector<std::string> labels;          ///< column labels, "time" first
  std::vector<std::vector<double>> rows;    ///< rows[i][0] is the time [s]

  /// Index of the column with this exact label, nullopt if there is none.
  std::optional<size_t> column(std::string_view label) const;
  /// Index of the column with this label; throws InputError(name, "no column \"label\"") if absent.
  size_t require_column(std::string_view label) const;
};

/// Parses storage text. `source_name` names the text in messages (a path or "<string>").
/// Throws InputError with where() = "<source_name>:<line>" and a reason for: no `endheader`,
/// no label line, a first label other than "time", duplicate labels, a row with the wrong
/// number of columns, a cell that is not a finite number, a time that does not increase, an
/// `nRows`/`nColumns` header that disagrees with the table, an `inDegrees` other than yes/no.
StorageTable parse_storage(std::string_view text, const std::string& source_name);

/// Reads and parses a .sto file; InputError(path, "cannot open storage file") if unreadable.
StorageTable read_storage_file(const std::string& path);

/// The table as .sto text: name line (if any), version=1, nRows, nColumns, inDegrees=yes|no,
/// endheader, tab-separated labels and rows, numbers in %.17g (parse_storage reads back the
/// same doubles). Throws NonFiniteError for a NaN or infinite value, InputError if a row's length
/// differs from the labels' (the table is the caller's, so that is a programming error made visible).
std::string write_storage(const StorageTable& table);

/// Value of column `column` at time t by linear interpolation between the two rows around t;
/// outside [first time, last time] the end value is held (no extrapolation).
/// Precondition: a table obeying the invariant with at least one row. O(log rows).
double interpolate_storage_column(const StorageTable& table, size_t column, double t);

}  // namespace eyesim
