#include "app/dataset/files.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>

#include <opencv2/imgcodecs.hpp>

#include "app/dataset/sha256.hpp"
#include "app/infra/errors.hpp"

namespace sm7::app {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

constexpr const char* kTmpPrefix = ".tmp-";

void write_whole(const fs::path& path, const std::string& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) throw UserError(path.string() + ": cannot be written: " + std::strerror(errno));
  const std::size_t n = std::fwrite(bytes.data(), 1, bytes.size(), f);
  const int write_errno = errno;
  const bool flushed = std::fflush(f) == 0;
  const int flush_errno = errno;
  const bool closed = std::fclose(f) == 0;
  if (n != bytes.size() || !flushed || !closed) {
    std::error_code ec;
    fs::remove(path, ec);
    const int e = n != bytes.size() ? write_errno : flush_errno;
    throw UserError(path.string() + ": cannot be written: " + std::strerror(e != 0 ? e : EIO) +
                    " (is the disk full?)");
  }
}

void make_dirs(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw UserError(dir.string() + ": cannot create the folder (" + ec.message() + ")");
}

void replace_dir(const fs::path& tmp, const fs::path& target) {
  std::error_code ec;
  fs::remove_all(target, ec);
  fs::rename(tmp, target, ec);
  if (ec) throw UserError(target.string() + ": cannot be written (" + ec.message() + ")");
}

std::string tmp_sample_name(int index) {
  return std::string(kTmpPrefix) + fs::path(sample_dir_name(index)).filename().string() + "-" +
         std::to_string(::getpid());
}

// A fresh, empty temporary folder for sample `index` inside dir's samples folder.
fs::path fresh_tmp_sample_dir(const fs::path& dir, int index) {
  const fs::path samples = dir / kSamplesDir;
  make_dirs(samples);
  const fs::path tmp = samples / tmp_sample_name(index);
  std::error_code ec;
  fs::remove_all(tmp, ec);
  make_dirs(tmp);
  return tmp;
}

}  // namespace

std::string sample_dir_name(int index) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%s/%06d", kSamplesDir, index);
  return buf;
}

void write_bytes_atomically(const fs::path& path, const std::string& bytes) {
  const fs::path tmp = path.parent_path() / (std::string(kTmpPrefix) + path.filename().string() +
                                             "-" + std::to_string(::getpid()));
  write_whole(tmp, bytes);
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw UserError(path.string() + ": cannot be written (" + ec.message() + ")");
  }
}

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UserError(path.string() + ": cannot be read");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

cv::Mat read_png(const fs::path& path) {
  const std::string bytes = read_bytes(path);
  const std::vector<std::uint8_t> buf(bytes.begin(), bytes.end());
  return cv::imdecode(buf, cv::IMREAD_UNCHANGED);
}

void write_sample(const fs::path& dir, int index, const std::vector<NamedFile>& files) {
  const fs::path tmp = fresh_tmp_sample_dir(dir, index);
  Json manifest;
  manifest["index"] = index;
  manifest["files"] = Json::array();
  try {
    std::string sums;  // sha256sum's format: "<64 hex digits>  <name>"
    const auto add = [&](const std::string& name, const std::string& bytes) {
      write_whole(tmp / name, bytes);
      const std::string sha256 = sha256_hex(bytes);
      manifest["files"].push_back({{"name", name}, {"bytes", bytes.size()}, {"sha256", sha256}});
      return sha256;
    };
    for (const auto& [name, bytes] : files) sums += add(name, bytes) + "  " + name + "\n";
    add(kSha256SumsFile, sums);
    write_whole(tmp / kManifestFile, manifest.dump(1) + "\n");  // last: the sample is complete
  } catch (const UserError& e) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    // Name the sample's folder, not the temporary one.
    std::string message = e.what();
    const std::string from = tmp.string(), to = (dir / sample_dir_name(index)).string();
    if (const auto at = message.find(from); at != std::string::npos)
      message.replace(at, from.size(), to);
    throw UserError(message);
  }
  replace_dir(tmp, dir / sample_dir_name(index));
}

bool sample_complete(const fs::path& dir, int index) {
  const fs::path sample = dir / sample_dir_name(index);
  std::error_code ec;
  if (!fs::is_regular_file(sample / kManifestFile, ec)) return false;
  try {
    std::ifstream in(sample / kManifestFile, std::ios::binary);
    const Json manifest = Json::parse(in);
    if (manifest.at("index").get<int>() != index) return false;
    bool has_labels = false;
    for (const auto& f : manifest.at("files")) {
      const std::string name = f.at("name").get<std::string>();
      const fs::path path = sample / name;
      if (!fs::is_regular_file(path, ec) ||
          fs::file_size(path, ec) != f.at("bytes").get<std::uint64_t>())
        return false;
      if (sha256_hex(read_bytes(path)) != f.at("sha256").get<std::string>()) return false;
      has_labels = has_labels || name == kLabelsFile;
    }
    return has_labels;
  } catch (const std::exception&) {
    return false;
  }
}

std::vector<int> scan_samples(const fs::path& dir, bool remove_invalid) {
  std::vector<int> complete;
  const fs::path samples = dir / kSamplesDir;
  std::error_code ec;
  if (!fs::is_directory(samples, ec)) return complete;
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(samples, ec)) entries.push_back(e.path());
  for (const auto& path : entries) {
    const std::string name = path.filename().string();
    if (name.rfind(kTmpPrefix, 0) == 0) {
      fs::remove_all(path, ec);  // an interrupted write
      continue;
    }
    const bool numeric = name.size() == 6 && std::all_of(name.begin(), name.end(), ::isdigit);
    if (!numeric) continue;
    const int index = std::stoi(name);
    if (sample_complete(dir, index)) {
      complete.push_back(index);
    } else if (remove_invalid) {
      fs::remove_all(path, ec);
    }
  }
  std::sort(complete.begin(), complete.end());
  return complete;
}

Json read_sample_labels(const fs::path& dir, int index) {
  std::ifstream in(dir / sample_dir_name(index) / kLabelsFile, std::ios::binary);
  const std::string file = (dir / sample_dir_name(index) / kLabelsFile).string();
  if (!in) throw UserError(file + ": cannot be read");
  Json labels = Json::parse(in);
  // Samples made before the masks, the depth and the tag's pose were labelled cannot give the BOP
  // and COCO files; their spec identity is the same, so resuming would mix them with new ones.
  if (!labels.contains("tag_model")) {
    throw UserError(
        file +
        ": made by an earlier sm7sim, without the masks, depth and tag pose (no "
        "'tag_model') that the BOP and COCO files need; make the dataset again (--force)");
  }
  return labels;
}

void copy_sample(const fs::path& from, const fs::path& to, int index) {
  const fs::path tmp = fresh_tmp_sample_dir(to, index);
  const fs::path src = from / sample_dir_name(index);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(src)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  // The manifest last, as when the sample was made.
  std::stable_partition(names.begin(), names.end(),
                        [](const std::string& n) { return n != kManifestFile; });
  try {
    for (const auto& n : names) write_whole(tmp / n, read_bytes(src / n));
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
  replace_dir(tmp, to / sample_dir_name(index));
}

Json read_dataset_file(const fs::path& dir) {
  const fs::path path = dir / kDatasetFile;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw UserError(dir.string() + ": not a dataset folder (no " + kDatasetFile + ")");
  try {
    std::ifstream in(path, std::ios::binary);
    return Json::parse(in);
  } catch (const std::exception& e) {
    throw UserError(path.string() + ": not a valid dataset file (" + e.what() + ")");
  }
}

// The temporaries of the layout's own top-level files (".tmp-<file>-<pid>", written by
// write_bytes_atomically) that a killed run left: removed before anything else, so a resumed folder
// holds only what a clean run writes, and a folder that held nothing but them counts as empty.
void remove_own_temporaries(const fs::path& dir, const std::vector<std::string>& report_files) {
  std::vector<std::string> own = report_files;
  own.push_back(kDatasetFile);
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    for (const auto& file : own) {
      const std::string prefix = std::string(kTmpPrefix) + file + "-";
      if (name.size() > prefix.size() && name.rfind(prefix, 0) == 0 &&
          name.find_first_not_of("0123456789", prefix.size()) == std::string::npos) {
        fs::remove(entry.path(), ec);
      }
    }
  }
}

void prepare_dataset_dir(const fs::path& dir, const Json& dataset, bool force,
                         const std::vector<std::string>& report_files) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw UserError(dir.string() + ": exists and is not a folder");
  if (fs::is_directory(dir, ec)) remove_own_temporaries(dir, report_files);
  const bool empty = !fs::exists(dir, ec) || fs::is_empty(dir, ec);
  bool same = false;
  std::string previous;
  if (!empty && fs::is_regular_file(dir / kDatasetFile, ec)) {
    try {
      const Json old = read_dataset_file(dir);
      same = old.value("spec_identity", "") == dataset.at("spec_identity").get<std::string>();
      previous =
          old.value("name", "?") + " (spec identity " + old.value("spec_identity", "?") + ")";
    } catch (const UserError&) {
      same = false;
    }
  }
  if (!empty && !same) {
    if (!force) {
      throw UserError(dir.string() +
                      ": the folder is not empty and is not a previous run of this spec" +
                      (previous.empty() ? std::string() : ", but of " + previous) +
                      "; choose another -o folder, or pass --force to replace its dataset files");
    }
    fs::remove_all(dir / kSamplesDir, ec);
    fs::remove(dir / kDatasetFile, ec);
    for (const auto& f : report_files) fs::remove_all(dir / f, ec);  // files and folders (bop/)
  }
  make_dirs(dir);
  write_bytes_atomically(dir / kDatasetFile, dataset.dump(2) + "\n");
}

}  // namespace sm7::app
