// Paths written into a file, relative to that file's folder: a scenario names its robot
// and track files so, and a run folder names its scenario so. A relative path then reads
// the same from any working folder, and a tree moved whole still finds what it names.
#pragma once

#include <string>

namespace magnav {

// `file` (as the user gave it: relative to the working folder, or absolute) as it is to
// be written into a file in `folder`: relative to `folder`, or absolute when given so.
// Worked out on the names alone (no links followed), so the same names give the same text.
std::string path_from_folder(const std::string& folder, const std::string& file);

// A path read from a file in `folder`: absolute as it is, else joined to `folder`.
std::string path_in_folder(const std::string& folder, const std::string& recorded);

}  // namespace magnav
