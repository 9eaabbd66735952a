// What can still be read of a results file, copied into a new one: a run taken up again
// writes into a fresh copy, so a file damaged by a full disk or a kill mid-write (links
// that no longer delete, chunks past its end) does not stop the resume.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace cfddem {

// Copies `from` into the new file `to` object by object. A group or dataset that does
// not copy whole is taken apart: a group's members one by one (a group with attributes,
// a snapshot, is kept whole or lost), a series column up to its first unreadable row.
// Returns what was left out, one line each (empty: a whole copy). Throws when `to` cannot
// be written (no room).
std::vector<std::string> salvage_results(const std::filesystem::path& from, const std::filesystem::path& to);

}  // namespace cfddem
