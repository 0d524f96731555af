#pragma once
// Files a stage reads by path rather than as artifacts (KAIST frames, `reconstruct.input`, the
// flat fields of user frames): dependencies by content, as DVC treats them (issue 25). The stage
// notes each file it reads (size, modification time, SHA-256) and each folder it lists (the
// sorted list of the regular files below it); every artifact it writes holds the manifest
// (/input_files, docs/artifacts.md). A later check compares sizes and times first and hashes only
// the files whose size or time changed, so a status over all of KAIST stays within seconds;
// a changed, added or removed file makes the stage stale (`make`, `make status`).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace lwir::io {

// Thread-safe; noting a file twice records it once.
void note_input_file(const std::filesystem::path& path);
// A folder whose listing decides which files are read (a KAIST root, an input directory).
void note_input_tree(const std::filesystem::path& directory);
// A file, or a folder with every regular file below it (its listing and each file's content).
void note_input_path(const std::filesystem::path& path);
// What this process has noted: {"files": [[path, size, mtime_ns, sha256], ...],
// "trees": [[path, file count, SHA-256 of the sorted relative paths], ...]}; null when nothing.
nlohmann::json noted_input_files();

// The differences between `manifest` and the files as they are now, one line each ("changed:
// P", "removed: P", "files added or removed under D (N files, was M)"); empty when none.
std::vector<std::string> input_file_changes(const nlohmann::json& manifest);
// The same for the manifest an artifact holds (none: no changes; unreadable: no changes here,
// since make's identity check already reruns a damaged artifact's stage).
std::vector<std::string> artifact_input_changes(const std::filesystem::path& artifact);

}  // namespace lwir::io
