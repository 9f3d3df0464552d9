#include "usolver/motion/data_split.hpp"
#include "usolver/core/data_dir.hpp"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "text_lines.hpp"

namespace usolver::motion {
namespace {

std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) out.emplace_back();
    else out.back() += c;
  }
  return out;
}

}  // namespace

std::vector<ManifestEntry> read_manifest(const std::string& path) {
  detail::TextLines in(path);
  std::string line;
  if (!in.next(line)) in.fail("expected a header line, got an empty file");
  const auto header = csv_fields(line);
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) in.fail("expected a '" + name + "' column in the header");
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t amc = column("amc"), asf = column("asf"), subject = column("subject"), take = column("take"),
                    frames = column("frames"), fps = column("fps"), seconds = column("seconds");
  std::vector<ManifestEntry> out;
  while (in.next(line)) {
    if (line.empty()) continue;
    auto f = csv_fields(line);
    if (f.size() < header.size()) in.fail("expected " + std::to_string(header.size()) + " fields, got " + std::to_string(f.size()));
    ManifestEntry e;
    e.amc = f[amc];
    e.asf = f[asf];
    e.subject = f[subject];
    e.take = f[take];
    e.frames = static_cast<int>(in.number(f[frames]));
    e.fps = in.number(f[fps]);
    e.seconds = in.number(f[seconds]);
    auto optional = [&](const char* name) {
      const auto it = std::find(header.begin(), header.end(), name);
      return it == header.end() ? std::string() : f[static_cast<std::size_t>(it - header.begin())];
    };
    e.source = optional("source");
    e.license = optional("license");
    e.note = optional("note");
    out.push_back(e);
  }
  return out;
}

const char* to_string(Split s) {
  switch (s) {
    case Split::train: return "train";
    case Split::validation: return "validation";
    case Split::test: return "test";
  }
  return "?";
}

Split split_from_string(const std::string& name) {
  for (Split s : {Split::train, Split::validation, Split::test})
    if (name == to_string(s)) return s;
  throw std::invalid_argument("expected a split train, validation or test, got '" + name + "'");
}

Split DataSplit::of(const std::string& subject) const {
  for (Split s : {Split::train, Split::validation, Split::test}) {
    const auto& v = subjects[static_cast<int>(s)];
    if (std::find(v.begin(), v.end(), subject) != v.end()) return s;
  }
  throw BadInputError("the split file assigns no split to subject '" + subject + "'");
}

DataSplit load_data_split(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw BadInputError(path + ": cannot open the split file");
  DataSplit d;
  try {
    const auto j = nlohmann::json::parse(in);
    for (Split s : {Split::train, Split::validation, Split::test})
      d.subjects[static_cast<int>(s)] = j.at(to_string(s)).get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw BadInputError(path + ": expected train, validation and test subject lists: " + e.what());
  }
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b)
      for (const auto& s : d.subjects[a])
        if (std::find(d.subjects[b].begin(), d.subjects[b].end(), s) != d.subjects[b].end())
          throw BadInputError(path + ": subject '" + s + "' is in both " + to_string(Split(a)) + " and " + to_string(Split(b)));
  return d;
}

std::string default_data_split_path() { return data_path("profiles/splits.json"); }

}  // namespace usolver::motion
