#pragma once
// A dataset folder on disk, written so that nothing is lost and nothing is half-written:
//
//   DIR/dataset.json             the spec's identity (a folder is resumed only by the same spec)
//   DIR/samples/NNNNNN/          one folder per sample: <camera>.png, labels.json, SHA256SUMS,
//                                manifest.json
//
// A sample is written into a hidden folder DIR/samples/.tmp-NNNNNN-PID: its files, SHA256SUMS (their
// SHA-256 in sha256sum's format, so `sha256sum -c SHA256SUMS` in the folder verifies them), then its
// manifest (every file's size and SHA-256, SHA256SUMS included) last, and the folder is renamed into place: a sample folder is complete iff
// its manifest exists and every file matches it. Anything else (a leftover temporary folder, a
// sample whose files disagree with its manifest) is removed and made again on resume.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

namespace sm7::app {

inline constexpr const char* kDatasetFile = "dataset.json";
inline constexpr const char* kSamplesDir = "samples";
inline constexpr const char* kManifestFile = "manifest.json";
inline constexpr const char* kLabelsFile = "labels.json";
inline constexpr const char* kSha256SumsFile = "SHA256SUMS";

using NamedFile = std::pair<std::string, std::string>;  // name, bytes

// "samples/000042"
std::string sample_dir_name(int index);

// Writes bytes to path through a temporary file and a rename; a failed write (a full disk) is a
// UserError naming the file and the system's reason.
void write_bytes_atomically(const std::filesystem::path& path, const std::string& bytes);
std::string read_bytes(const std::filesystem::path& path);
// A PNG file of the dataset decoded as written (OpenCV's codec, IMREAD_UNCHANGED: 8- or 16-bit, 1 or
// 3 channels); an empty cv::Mat when its bytes are no image (the caller says what it expected).
cv::Mat read_png(const std::filesystem::path& path);

// Writes the sample's files and its manifest, then renames the folder into place (replacing an
// incomplete one).
void write_sample(const std::filesystem::path& dir, int index, const std::vector<NamedFile>& files);

// True when DIR/samples/NNNNNN has a manifest for `index` and every file matches it.
bool sample_complete(const std::filesystem::path& dir, int index);

// Indices of the complete samples in dir, ascending. Removes leftover temporary folders; with
// remove_invalid also the sample folders that are not complete.
std::vector<int> scan_samples(const std::filesystem::path& dir, bool remove_invalid);

nlohmann::ordered_json read_sample_labels(const std::filesystem::path& dir, int index);

// Copies a complete sample from one dataset folder into another (through a temporary folder).
void copy_sample(const std::filesystem::path& from, const std::filesystem::path& to, int index);

// Makes `dir` ready for a dataset with this dataset.json: missing or empty folders are fine, and so
// is a previous run of the same spec (resumed). Anything else is refused (UserError) unless force,
// which removes the dataset files of the previous run (dataset.json, samples/, the reports) and
// leaves other files alone. Writes dataset.json.
void prepare_dataset_dir(const std::filesystem::path& dir, const nlohmann::ordered_json& dataset,
                         bool force, const std::vector<std::string>& report_files);

nlohmann::ordered_json read_dataset_file(
    const std::filesystem::path& dir);  // UserError if not a dataset

}  // namespace sm7::app
