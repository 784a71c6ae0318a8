// Reads a coflow recording with the reference MCAP reader (@mcap/core's indexed reader) and
// checks it against what the recorder says it wrote (its summary JSON).
//   node check_recording.mjs FILE.mcap SUMMARY.json          every channel, schema, count
//   node check_recording.mjs --same A.mcap B.mcap            B holds A's payloads, in order
//   node check_recording.mjs --same-topic T A.mcap B.mcap    topic T: the same messages in
//                                                            both, byte for byte, in order
//   node check_recording.mjs --same-steps T A.mcap B.mcap    topic T (its step a uint64 at body
//       offset 8, as CentroidSetpoint's): every step in both files has the same bytes in each;
//       prints {"a", "b", "both"}: the steps each holds and those compared
// Exit 0 when every check holds; each failed check is one line on stderr.
import { McapIndexedReader } from "@mcap/core";
import { decompress as zstdDecompress } from "fzstd";
import lz4 from "lz4js";
import { open, readFile } from "node:fs/promises";

const decompressHandlers = {
  lz4: (buffer, size) => Uint8Array.from(lz4.decompress(buffer, Number(size))),
  zstd: (buffer, size) => zstdDecompress(buffer, new Uint8Array(Number(size))),
};

let failures = 0;
let passes = 0;
function check(ok, what) {
  if (ok) {
    passes += 1;
  } else {
    failures += 1;
    console.error(`FAIL: ${what}`);
  }
}

async function openMcap(path) {
  const handle = await open(path, "r");
  const { size } = await handle.stat();
  const readable = {
    size: async () => BigInt(size),
    read: async (offset, length) => {
      const buf = new Uint8Array(Number(length));
      await handle.read(buf, 0, Number(length), Number(offset));
      return buf;
    },
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  return { reader, handle, size };
}

// Every message of every channel, by topic.
async function messagesByTopic(reader) {
  const byTopic = new Map();
  let lastLogTime = -1n;
  let ordered = true;
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    if (m.logTime < lastLogTime) ordered = false;
    lastLogTime = m.logTime;
    const topic = reader.channelsById.get(m.channelId).topic;
    if (!byTopic.has(topic)) byTopic.set(topic, []);
    byTopic.get(topic).push(m);
  }
  // The recorder's take order (its per-channel count): a writer's order for a reliable
  // topic, whatever the reception times of retransmitted samples say.
  for (const list of byTopic.values()) list.sort((a, b) => a.sequence - b.sequence);
  return { byTopic, ordered };
}

async function checkAgainstSummary(file, summaryFile) {
  const json = JSON.parse(await readFile(summaryFile, "utf8"));
  const summary = json.record ?? json; // coflow run's summary.json, or coflow record's
  const { reader, handle } = await openMcap(file);
  check(reader.channelsById.size === summary.channels.length,
    `${reader.channelsById.size} channels, the recorder says ${summary.channels.length}`);
  check(reader.schemasById.size === summary.schemas.length,
    `${reader.schemasById.size} schemas, the recorder says ${summary.schemas.length}`);
  check(reader.chunkIndexes.length === summary.chunks,
    `${reader.chunkIndexes.length} chunk indexes, the recorder says ${summary.chunks}`);
  const stats = reader.statistics;
  check(stats !== undefined && stats.messageCount === BigInt(summary.messages),
    `statistics: ${stats?.messageCount} messages, the recorder says ${summary.messages}`);
  for (const s of summary.schemas) {
    const schema = reader.schemasById.get(s.id);
    check(schema !== undefined && schema.name === s.name && schema.encoding === "omgidl",
      `schema ${s.id} ${s.name}: ${schema?.name} ${schema?.encoding}`);
    const shortName = s.name.split("::").pop();
    const text = schema ? new TextDecoder().decode(schema.data) : "";
    check(new RegExp(`struct\\s+${shortName}\\s*\\{`).test(text) && !text.includes("#include"),
      `schema ${s.name}: its IDL defines the struct and includes nothing`);
  }
  const { byTopic, ordered } = await messagesByTopic(reader);
  check(ordered, "readMessages yields messages in log-time order");
  let total = 0;
  for (const c of summary.channels) {
    const channel = reader.channelsById.get(c.id);
    check(channel !== undefined && channel.topic === c.topic && channel.messageEncoding === "cdr",
      `channel ${c.id}: ${channel?.topic} ${channel?.messageEncoding}, expected ${c.topic} cdr`);
    const schema = channel ? reader.schemasById.get(channel.schemaId) : undefined;
    check(schema?.name === c.schema, `channel ${c.topic}: schema ${schema?.name}, expected ${c.schema}`);
    const n = byTopic.get(c.topic)?.length ?? 0;
    total += n;
    check(n === c.messages, `channel ${c.topic}: ${n} messages read, the recorder says ${c.messages}`);
    check(stats?.channelMessageCounts.get(c.id) === BigInt(c.messages),
      `channel ${c.topic}: statistics say ${stats?.channelMessageCounts.get(c.id)}`);
    // A sample on the wire starts with its CDR encapsulation header (00 01: little endian).
    const first = byTopic.get(c.topic)?.[0];
    check(first === undefined || (first.data[0] === 0 && first.data[1] === 1),
      `channel ${c.topic}: payload starts with the CDR encapsulation`);
  }
  check(total === summary.messages, `${total} messages read, the recorder says ${summary.messages}`);
  const metadata = [];
  for await (const m of reader.readMetadata({ name: "coflow" })) metadata.push(m);
  check(metadata.length === 1, `${metadata.length} "coflow" metadata records`);
  const md = metadata[0]?.metadata ?? new Map();
  // A recording of a run knows its scenario; one of a replay (no run) only the version.
  const keys = ["coflow_version", "clock", "scenario_file"];
  if (md.get("scenario_file")) keys.push("scenario", "team_size");
  for (const key of keys) check(md.has(key), `metadata has ${key}`);
  const compressions = new Set(reader.chunkIndexes.map((c) => c.compression));
  console.log(`${file}: ${summary.messages} messages, ${summary.channels.length} channels, ` +
    `${reader.chunkIndexes.length} chunks (${[...compressions].join(",") || "none"})`);
  await handle.close();
}

async function checkSame(fileA, fileB) {
  const a = await openMcap(fileA);
  const b = await openMcap(fileB);
  const ma = (await messagesByTopic(a.reader)).byTopic;
  const mb = (await messagesByTopic(b.reader)).byTopic;
  check(ma.size === mb.size, `${mb.size} topics replayed, ${ma.size} recorded`);
  for (const [topic, listA] of ma) {
    const listB = mb.get(topic) ?? [];
    check(listA.length === listB.length, `${topic}: ${listB.length} of ${listA.length} messages`);
    // A keyed topic's reader hands samples out by instance, so its take order is not the
    // writer's: there every payload must be there, in any order.
    const channel = [...a.reader.channelsById.values()].find((c) => c.topic === topic);
    const schemaText = new TextDecoder().decode(a.reader.schemasById.get(channel.schemaId).data);
    const keyed = new RegExp(`struct\\s+${channel.metadata.get("type").split("::").pop()}\\s*\\{[^}]*@key`).test(schemaText);
    const hex = (m) => Buffer.from(m.data).toString("hex");
    const xs = listA.map(hex);
    const ys = listB.map(hex);
    if (keyed) {
      console.log(`${topic}: keyed, compared in any order`);
      xs.sort();
      ys.sort();
    }
    const n = Math.min(xs.length, ys.length);
    let firstDiff = -1;
    for (let i = 0; i < n && firstDiff < 0; i += 1) if (xs[i] !== ys[i]) firstDiff = i;
    check(firstDiff < 0, `${topic}: message ${firstDiff} differs`);
  }
  await a.handle.close();
  await b.handle.close();
}

// One topic's messages in both files: the same count, and message i's bytes the same in
// each, in the writer's order (the recorder's per-channel sequence).
async function checkSameTopic(topic, fileA, fileB) {
  const a = await openMcap(fileA);
  const b = await openMcap(fileB);
  const xs = (await messagesByTopic(a.reader)).byTopic.get(topic) ?? [];
  const ys = (await messagesByTopic(b.reader)).byTopic.get(topic) ?? [];
  check(xs.length > 0, `${topic}: ${fileA} has messages`);
  check(xs.length === ys.length, `${topic}: ${ys.length} messages, ${xs.length} recorded`);
  const n = Math.min(xs.length, ys.length);
  let same = 0;
  let firstDiff = -1;
  for (let i = 0; i < n; i += 1) {
    if (Buffer.compare(Buffer.from(xs[i].data), Buffer.from(ys[i].data)) === 0) {
      same += 1;
    } else if (firstDiff < 0) {
      firstDiff = i;
    }
  }
  check(firstDiff < 0, `${topic}: message ${firstDiff} differs (${same} of ${n} the same)`);
  console.log(`${topic}: ${same} of ${xs.length} messages byte for byte the same`);
  await a.handle.close();
  await b.handle.close();
}

// A sample's step: the uint64 after sample_time_ns (CDR little endian, after the 4-byte
// encapsulation); null when the payload is not little-endian CDR of that length.
function stepOf(data) {
  if (data.length < 20 || data[0] !== 0 || data[1] !== 1) return null;
  return Buffer.from(data).readBigUInt64LE(12);
}

// One topic by step: a recording with gaps (a recorder that missed samples says how many)
// still has each step it holds compared with the other file's.
async function checkSameSteps(topic, fileA, fileB) {
  const a = await openMcap(fileA);
  const b = await openMcap(fileB);
  const bySteps = async (r, file) => {
    const map = new Map();
    for (const m of (await messagesByTopic(r.reader)).byTopic.get(topic) ?? []) {
      const step = stepOf(m.data);
      check(step !== null, `${topic} in ${file}: a payload without a step`);
      check(!map.has(step), `${topic} in ${file}: step ${step} twice`);
      map.set(step, m.data);
    }
    return map;
  };
  const xs = await bySteps(a, fileA);
  const ys = await bySteps(b, fileB);
  let both = 0;
  let firstDiff = null;
  for (const [step, data] of xs) {
    const other = ys.get(step);
    if (other === undefined) continue;
    both += 1;
    if (firstDiff === null && Buffer.compare(Buffer.from(data), Buffer.from(other)) !== 0) {
      firstDiff = step;
    }
  }
  check(both > 0, `${topic}: no step in both files`);
  check(firstDiff === null, `${topic}: step ${firstDiff} differs`);
  console.log(JSON.stringify({ a: xs.size, b: ys.size, both }));
  await a.handle.close();
  await b.handle.close();
}

try {
  if (process.argv[2] === "--same-steps") {
    await checkSameSteps(process.argv[3], process.argv[4], process.argv[5]);
  } else if (process.argv[2] === "--same-topic") {
    await checkSameTopic(process.argv[3], process.argv[4], process.argv[5]);
  } else if (process.argv[2] === "--same") {
    await checkSame(process.argv[3], process.argv[4]);
  } else {
    await checkAgainstSummary(process.argv[2], process.argv[3]);
  }
} catch (e) {
  failures += 1;
  console.error(`FAIL: ${e.message}`);
}
console.log(`${passes} passed, ${failures} failed`);
process.exit(failures === 0 ? 0 : 1);
