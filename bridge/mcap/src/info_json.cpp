#include "rover/mcap/info_json.hpp"

namespace rover::mcap {

nlohmann::json InfoJson(const FileInfo& info) {
  nlohmann::json j;
  j["file_size_bytes"] = info.file_size_bytes;
  j["profile"] = info.profile;
  j["library"] = info.library;
  j["complete"] = info.complete;
  j["used_summary"] = info.used_summary;
  j["scan_reason"] = info.scan_reason;
  j["message_count"] = info.message_count;
  j["start_time_ns"] = info.start_time;
  j["end_time_ns"] = info.end_time;
  j["duration_s"] = info.duration_s;
  j["schema_count"] = info.schema_count;
  j["chunk_count"] = info.chunks.size();
  nlohmann::json channels = nlohmann::json::array();
  for (const auto& c : info.channels) {
    channels.push_back({{"id", c.id},
                        {"topic", c.topic},
                        {"schema_name", c.schema_name},
                        {"schema_encoding", c.schema_encoding},
                        {"message_encoding", c.message_encoding},
                        {"message_count", c.message_count},
                        {"rate_hz", c.rate_hz},
                        {"metadata", c.metadata}});
  }
  j["channels"] = channels;
  nlohmann::json compression = nlohmann::json::object();
  for (const auto& [name, c] : info.compression) {
    compression[name.empty() ? "none" : name] = {{"chunks", c.chunks},
                                                 {"compressed_bytes", c.compressed_bytes},
                                                 {"uncompressed_bytes", c.uncompressed_bytes}};
  }
  j["compression"] = compression;
  nlohmann::json metadata = nlohmann::json::array();
  for (const auto& m : info.metadata) metadata.push_back({{"name", m.name}, {"metadata", m.metadata}});
  j["metadata"] = metadata;
  j["warnings"] = info.warnings;
  return j;
}

}  // namespace rover::mcap
