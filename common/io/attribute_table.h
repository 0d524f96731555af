#pragma once
// An artifact's scalar attributes as one table of (name, member) rows, written and read by the
// same table, so that an attribute cannot be written under one name and read under another, or
// forgotten by one side (issue 38: one table per artifact instead of hand-written walls).
#include <cstdint>
#include <string>
#include <variant>

#include "common/io/hdf5_file.h"

namespace lwir::io {

template <class Record>
struct AttributeRow {
  const char* name;
  std::variant<double Record::*, int Record::*, std::int64_t Record::*, std::string Record::*>
      member;
};

template <class Record, class Table>
void write_attributes(Hdf5File& file, const Table& table, const Record& record,
                      const std::string& object = "/") {
  for (const auto& row : table)
    std::visit(
        [&](auto member) {
          using Value = std::decay_t<decltype(record.*member)>;
          if constexpr (std::is_same_v<Value, int>)
            file.set_attribute(object, row.name, std::int64_t(record.*member));
          else
            file.set_attribute(object, row.name, record.*member);
        },
        row.member);
}

template <class Record, class Table>
void read_attributes(const Hdf5File& file, const Table& table, Record& record,
                     const std::string& object = "/") {
  for (const auto& row : table)
    std::visit(
        [&](auto member) {
          using Value = std::decay_t<decltype(record.*member)>;
          if constexpr (std::is_same_v<Value, double>)
            record.*member = file.double_attribute(object, row.name);
          else if constexpr (std::is_same_v<Value, std::string>)
            record.*member = file.string_attribute(object, row.name);
          else
            record.*member = Value(file.int_attribute(object, row.name));
        },
        row.member);
}

}  // namespace lwir::io
