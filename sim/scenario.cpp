#include "sim/scenario.hpp"

#include "core/track_route.hpp"

#include <algorithm>
#include <filesystem>

#include "core/declared_field_json.hpp"
#include "core/error.hpp"
#include "core/json_reader.hpp"
#include "core/paths.hpp"
#include "core/track_file.hpp"
#include "core/track_json.hpp"
#include "core/track_route.hpp"
#include "firmware/params_json.hpp"
#include "sim/scenario_fields.hpp"

namespace magnav::sim {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const ValueSource& where, const std::string& why) {
  throw InputError(where.file + ": " + (where.json_path.empty() ? std::string() : where.json_path + ": ") + why);
}

ValueSource child(const ValueSource& where, const std::string& key) {
  return {where.file, where.json_path + "/" + key};
}

// `at` is "" or "/3" (a field's array element).
ValueSource child_path(const ValueSource& where, const std::string& at) { return {where.file, where.json_path + at}; }

const ScenarioField* find_field(const std::string& path) { return find_declared_field(scenario_fields(), path); }

// A path that fields lie under ("robot.plant"), not a field itself.
bool is_group(const std::string& path) {
  if (path.empty()) return true;
  for (const ScenarioField& f : scenario_fields()) {
    if (std::string_view(f.name).starts_with(path + ".")) return true;
  }
  return path == kFirmwareGroup;
}

bool in_firmware(const std::string& path) {
  return path == kFirmwareGroup || path.starts_with(std::string(kFirmwareGroup) + ".");
}

std::string join(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

void set_field(ScenarioSpec& sc, const ScenarioField& f, const nlohmann::json& v, const ValueSource& where) {
  if (const std::optional<FieldError> e = set_field_json(sc, f, v)) fail(child_path(where, e->at), e->why);
}

void set_path(ScenarioSpec& sc, const std::string& path, const nlohmann::json& value, const ValueSource& where);

// Every key of an object under `prefix`; scalars before arrays, since an array's length
// may follow a count set beside it (hall_channels before hall_positions_mm).
void set_object(ScenarioSpec& sc, const std::string& prefix, const nlohmann::json& obj, const ValueSource& where) {
  if (!obj.is_object()) fail(where, "expected an object, got " + json_type_name(obj));
  for (bool arrays : {false, true}) {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      if (it.key().starts_with('_') || it.value().is_array() != arrays) continue;
      set_path(sc, join(prefix, it.key()), it.value(), child(where, it.key()));
    }
  }
}

void set_path(ScenarioSpec& sc, const std::string& path, const nlohmann::json& value, const ValueSource& where) {
  if (in_firmware(path)) {
    if (path == kFirmwareGroup) {
      // A whole firmware object: its own table checks the keys, in its own order.
      sc.robot.firmware = fw::firmware_params_from_json(value, where.file, where.json_path, sc.robot.firmware);
    } else {
      fw::set_firmware_param(sc.robot.firmware, path.substr(kFirmwareGroup.size() + 1), value, where.file,
                             where.json_path);
    }
    return;
  }
  if (path == "track") {
    if (!value.is_string()) fail(where, "expected a track file name, got " + json_type_name(value));
    sc.track_source = value.get<std::string>();
    sc.declared_track = load_track_file(sc.track_source);
    return;
  }
  if (const ScenarioField* f = find_field(path)) {
    set_field(sc, *f, value, where);
    return;
  }
  if (!is_group(path)) fail(where, "unknown key");
  set_object(sc, path, value, where);
}

std::string relative_to(const std::string& file, const std::string& p) {
  return path_in_folder(fs::path(file).parent_path().string(), p);
}

// A robot (a file or an inline object) or its overrides: the "robot" group, except its
// description, which is a comment.
void apply_robot(ScenarioSpec& sc, const nlohmann::json& robot, const ValueSource& where) {
  if (!robot.is_object()) fail(where, "expected an object, got " + json_type_name(robot));
  nlohmann::json rest = robot;
  if (rest.contains("description")) {
    if (!rest["description"].is_string()) fail(child(where, "description"), "expected a string");
    rest.erase("description");
  }
  set_object(sc, "robot", rest, where);
}

}  // namespace

ScenarioSpec load_scenario_spec_file(const std::string& path) {
  return scenario_spec_from_json(parse_json_file(path), path);
}

ScenarioSpec scenario_spec_from_json(const nlohmann::json& doc, const std::string& path) {
  const ValueSource root{path, ""};
  if (!doc.is_object()) fail({path, "/"}, "expected an object, got " + json_type_name(doc));
  ScenarioSpec sc;
  sc.source = path;
  for (const char* required : {"robot", "track", "seed"}) {
    if (!doc.contains(required)) fail(child(root, required), "missing required key");
  }
  // The robot first (its file, then the overrides), the scenario's own fields after.
  const nlohmann::json& robot = doc["robot"];
  if (robot.is_string()) {
    const std::string file = relative_to(path, robot.get<std::string>());
    apply_robot(sc, parse_json_file(file), {file, ""});
  } else if (robot.is_object()) {
    apply_robot(sc, robot, child(root, "robot"));
  } else {
    fail(child(root, "robot"), "expected a robot file name or an object, got " + json_type_name(robot));
  }
  if (doc.contains("overrides")) apply_robot(sc, doc["overrides"], child(root, "overrides"));
  if (!doc["track"].is_string())
    fail(child(root, "track"), "expected a track file name, got " + json_type_name(doc["track"]));
  set_path(sc, "track", relative_to(path, doc["track"].get<std::string>()), child(root, "track"));
  if (doc.contains("route")) {
    const nlohmann::json& r = doc["route"];
    if (!r.is_array()) fail(child(root, "route"), "expected a list of branch names, got " + json_type_name(r));
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (!r[i].is_string()) fail(child(child(root, "route"), std::to_string(i)), "expected a branch name");
      sc.route.push_back(r[i].get<std::string>());
    }
  }
  nlohmann::json rest = doc;
  for (const char* handled : {"robot", "overrides", "track", "route"}) rest.erase(handled);
  if (rest.contains("description")) {
    if (!rest["description"].is_string()) fail(child(root, "description"), "expected a string");
    rest.erase("description");
  }
  set_object(sc, "", rest, root);
  return sc;
}

Scenario load_scenario_file(const std::string& path) { return compile_scenario(load_scenario_spec_file(path)); }

void set_scenario_value(ScenarioSpec& sc, const std::string& path, const nlohmann::json& value,
                        const ValueSource& where) {
  set_path(sc, path, value, where);
}

void apply_scenario_assignment(ScenarioSpec& sc, const std::string& text, const std::string& label) {
  const auto eq = text.find('=');
  const std::string where = label + " " + text;
  if (eq == std::string::npos || eq == 0) throw InputError(where + ": expected PATH=VALUE");
  const std::string value = text.substr(eq + 1);
  nlohmann::json v = nlohmann::json::parse(value, nullptr, false);
  set_scenario_value(sc, text.substr(0, eq), v.is_discarded() ? nlohmann::json(value) : v, {where, ""});
}

std::optional<nlohmann::json> scenario_value(const ScenarioSpec& sc, const std::string& path) {
  if (path == "track") return nlohmann::json(sc.track_source);
  if (in_firmware(path) && path != kFirmwareGroup) {
    const nlohmann::json all = fw::firmware_params_to_json(sc.robot.firmware);
    const auto it = all.find(path.substr(kFirmwareGroup.size() + 1));
    if (it == all.end()) return std::nullopt;
    return (*it)["value"];
  }
  if (const ScenarioField* f = find_field(path)) return field_json(sc, *f);
  return std::nullopt;
}

Scenario compile_scenario(const ScenarioSpec& spec) {
  Scenario sc;
  sc.spec = spec;
  if (spec.robot.firmware.hall.channels != spec.robot.geometry.hall_channels) {
    throw InputError(spec.source +
                     ": /robot/firmware/hall/channels: " + std::to_string(spec.robot.firmware.hall.channels) +
                     " channels, but the geometry has " + std::to_string(spec.robot.geometry.hall_channels));
  }
  if (spec.start_s_mm >= spec.declared_track.length_mm) {
    throw InputError(spec.source + ": /start_s_mm: must lie on the track (shorter than its length)");
  }
  const EnvironmentParams& env = spec.environment;
  sc.strip = env.strip;
  sc.strip.width_mm = env.strip_width_mm.value_or(spec.declared_track.line_width_mm);
  // The environment edits the track's light, so every consumer sees the same world.
  sc.layout = spec.declared_track;
  if (!env.light_zones_enabled) sc.layout.light_zones.clear();
  if (env.light_zone_lux) {
    for (LightZone& z : sc.layout.light_zones) z.lux = *env.light_zone_lux;
  }
  if (env.ambient_lux) sc.layout.ambient_lux = *env.ambient_lux;
  for (std::size_t i = 0; i < spec.route.size(); ++i) {
    if (!find_branch(sc.layout, spec.route[i])) {
      throw InputError(spec.source + ": /route/" + std::to_string(i) + ": the track has no branch '" + spec.route[i] +
                       "'");
    }
  }
  sc.track = sc.layout.branches.empty() ? sc.layout : route_track(sc.layout, spec.route);
  if (spec.route_end_tag != 0) {
    const auto tag = std::find_if(sc.track.tags.begin(), sc.track.tags.end(),
                                  [&](const TrackTag& t) { return t.id == spec.route_end_tag; });
    if (tag == sc.track.tags.end()) {
      throw InputError(spec.source + ": /route_end_tag: tag " + std::to_string(spec.route_end_tag) +
                       " is not on the route");
    }
    sc.track = track_up_to(sc.track, tag->at_s_mm);
  }
  return sc;
}

nlohmann::json scenario_to_json(const ScenarioSpec& sc) {
  nlohmann::json j = nlohmann::json::object();
  for (const ScenarioField& f : scenario_fields()) j[f.name] = field_json(sc, f);
  const nlohmann::json firmware = fw::firmware_params_to_json(sc.robot.firmware);
  for (const auto& [key, entry] : firmware.items()) {
    j[std::string(kFirmwareGroup) + "." + key] = entry["value"];
  }
  j["track"] = sc.track_source;
  if (!sc.route.empty()) j["route"] = sc.route;
  j["track_layout"] = track_layout_json(sc.declared_track);
  return j;
}

}  // namespace magnav::sim
