#pragma once
// `coflow record`'s recorder: one raw reader (raw_type.hpp) per coflow topic and per instance
// of the per-agent ones, every sample written to an MCAP file (coflow::mcap) as it came off
// the wire, one channel per DDS topic, made when its first sample arrives. log_time is the
// sample's reception time, publish_time its source timestamp.
//
// Lost samples are counted, not hidden: `dropped` are samples the file refused (a write
// error), `missed` are gaps in a writer's sequence numbers (samples written before the
// recorder matched, or overwritten in a writer's history before the recorder had them).

#include <atomic>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "coflow/dds/participant.hpp"
#include "coflow/mcap/format.hpp"
#include "coflow/mcap/writer.hpp"

namespace coflow::record {

struct RecorderOptions {
  std::string path;  // the .mcap file, created or replaced
  mcap::Compression compression{mcap::Compression::kNone};
  // How the run's streams are delivered: durable in lockstep (the recorder's readers are
  // then reliable and keep every sample), latest_value on the wall clock (best effort).
  dds::Delivery delivery{dds::Delivery::kDurable};
  // Every reader reliable, the sensor class's too: for a source whose writers all are
  // (coflow replay); such a reader does not match a run's best-effort writers.
  bool reliable{false};
  mcap::StringMap metadata;  // the file's "coflow" Metadata record (scenario, team, version)
};

class Recorder {
 public:
  // Opens the file (RecordError when it cannot be written) and creates every reader.
  Recorder(const dds::ParticipantOptions& participant, RecorderOptions options);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Writes every sample from then until stop(), from the readers' listeners (on Fast DDS's
  // receive threads); before, the samples wait in the readers.
  void start();
  // Takes what the readers still hold, closes the file and says what it wrote:
  // {"file", "compression", "messages", "dropped", "missed", "chunks", "bytes",
  //  "channels": [{"id", "topic", "schema", "messages", "missed"}], "schemas": [{"id", "name",
  //  "encoding"}], "ok"}. Idempotent.
  nlohmann::json stop();
  std::uint64_t messages() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace coflow::record
