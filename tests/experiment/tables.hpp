#pragma once
// Reading an experiment's tables in tests: a table by its id, a cell's number.
#include <stdexcept>
#include <string>
#include <variant>

#include "workcell/experiment/experiment.hpp"

namespace workcell::experiment::test {

inline const Table& table(const Experiment& e, const std::string& id) {
  for (const auto& t : e.tables)
    if (t.id == id) return t;
  throw std::runtime_error("no table " + id);
}

inline double value(const Cell& c) { return std::get<double>(c.value); }

}  // namespace workcell::experiment::test
