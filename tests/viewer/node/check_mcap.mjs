// Reads an MCAP file with @mcap/core (Foxglove's reader, not ours) and checks it against what the writer
// says it wrote. Modes (exit 0 = the check holds, 1 = it does not, 2 = usage):
//   full FILE EXPECTED.json        indexed reader: statistics, per-channel counts, every message's topic,
//                                  log time and bytes; then the streaming reader to the footer (CRCs on)
//   truncated FILE EXPECTED.json MIN   a cut file: the indexed reader must refuse it; the streaming reader
//                                  must recover an exact prefix of the messages, at least MIN of them
//   recording FILE COUNT           a vf2 recording: COUNT messages, all JSON, on the vf2 channels
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { readFileSync } from "node:fs";

const [mode, file, arg3, arg4] = process.argv.slice(2);
if (!mode || !file) {
  console.error("usage: check_mcap.mjs full|truncated|recording FILE ...");
  process.exit(2);
}
const bytes = new Uint8Array(readFileSync(file));
const readable = {
  size: async () => BigInt(bytes.length),
  read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
};
const text = new TextDecoder();
let failed = false;
function check(ok, what) {
  console.log(`${ok ? "ok  " : "FAIL"} ${what}`);
  if (!ok) failed = true;
}

function streamAll(validateCrcs) {
  const reader = new McapStreamReader({ validateCrcs });
  reader.append(bytes);
  const channels = new Map();
  const messages = [];
  let footer = false;
  for (let r; (r = reader.nextRecord()); ) {
    if (r.type === "Channel") channels.set(r.id, r);
    if (r.type === "Message") messages.push({ topic: channels.get(r.channelId)?.topic, logTime: r.logTime, data: text.decode(r.data) });
    if (r.type === "Footer") footer = true;
  }
  return { messages, footer, done: reader.done() };
}

async function indexed() {
  const reader = await McapIndexedReader.Initialize({ readable });
  const topics = new Map([...reader.channelsById].map(([id, c]) => [id, c.topic]));
  const messages = [];
  for await (const m of reader.readMessages({ validateCrcs: true }))
    messages.push({ topic: topics.get(m.channelId), logTime: m.logTime, data: text.decode(m.data) });
  return { reader, topics, messages };
}

function sameMessage(a, e) {
  return a.topic === e.topic && a.logTime === BigInt(e.log_time) && a.data === e.data;
}

try {
  if (mode === "full") {
    const expected = JSON.parse(readFileSync(arg3, "utf8"));
    const { reader, topics, messages } = await indexed();
    check(reader.statistics !== undefined, "the summary has a Statistics record");
    check(reader.statistics && Number(reader.statistics.messageCount) === expected.messages.length,
          `statistics: ${reader.statistics?.messageCount} messages, expected ${expected.messages.length}`);
    check(reader.chunkIndexes.length === expected.chunks, `${reader.chunkIndexes.length} chunk indexes, expected ${expected.chunks}`);
    for (const [topic, n] of Object.entries(expected.per_topic)) {
      const id = [...topics].find(([, t]) => t === topic)?.[0];
      const counted = id === undefined ? undefined : Number(reader.statistics?.channelMessageCounts.get(id));
      check(counted === n, `channel ${topic}: statistics ${counted}, expected ${n}`);
    }
    check(messages.length === expected.messages.length, `indexed reader read ${messages.length} messages`);
    const bad = messages.findIndex((m, i) => !sameMessage(m, expected.messages[i]));
    check(bad < 0, bad < 0 ? "every message's topic, log time and bytes as written" : `message ${bad} differs: ${JSON.stringify(messages[bad], (k, v) => typeof v === "bigint" ? v.toString() : v)}`);
    const s = streamAll(true);
    check(s.footer && s.done, "streaming reader reaches the footer and the closing magic (CRCs checked)");
    check(s.messages.length === expected.messages.length, `streaming reader read ${s.messages.length} messages`);
  } else if (mode === "truncated") {
    const expected = JSON.parse(readFileSync(arg3, "utf8"));
    const min = Number(arg4);
    let refused = "";
    try {
      await McapIndexedReader.Initialize({ readable });
    } catch (e) {
      refused = String(e.message ?? e);
    }
    check(refused !== "", `the indexed reader refuses the cut file${refused ? ": " + refused : ""}`);
    let s;
    try {
      s = streamAll(true);
    } catch (e) {
      check(false, `streaming reader failed: ${e.message ?? e}`);
      s = { messages: [], footer: false };
    }
    check(!s.footer, "no footer in the cut file");
    check(s.messages.length >= min, `streaming reader recovered ${s.messages.length} messages up to the cut (at least ${min} expected)`);
    const bad = s.messages.findIndex((m, i) => !sameMessage(m, expected.messages[i]));
    check(bad < 0, "the recovered messages are exactly the first ones written");
  } else if (mode === "recording") {
    const count = Number(arg3);
    const { reader, messages } = await indexed();
    check(Number(reader.statistics?.messageCount) === count, `statistics: ${reader.statistics?.messageCount} messages, the recorder wrote ${count}`);
    check(messages.length === count, `indexed reader read ${messages.length} messages`);
    const want = ["/vf2/tf", "/vf2/scene", "/vf2/map", "/vf2/state", "/vf2/timing", "/vf2/haptic", "/vf2/log"];
    const seen = new Set(messages.map((m) => m.topic));
    check(want.every((t) => seen.has(t)), `messages on every channel (${[...seen].join(", ")})`);
    const notJson = messages.findIndex((m) => { try { JSON.parse(m.data); return false; } catch { return true; } });
    check(notJson < 0, "every message is JSON");
    const schemas = [...reader.schemasById.values()].map((x) => x.name);
    check(["foxglove.FrameTransforms", "foxglove.SceneUpdate", "foxglove.PointCloud", "foxglove.Log"].every((n) => schemas.includes(n)),
          `foxglove schemas present (${schemas.join(", ")})`);
    if (arg4) {
      const logs = messages.filter((m) => m.topic === "/vf2/log").map((m) => JSON.parse(m.data).message);
      check(logs.some((l) => l.includes(arg4)), `a log message contains "${arg4}"`);
    }
  } else {
    console.error(`unknown mode ${mode}`);
    process.exit(2);
  }
} catch (e) {
  check(false, `the reader refused the file: ${e.message ?? e}`);
}
process.exit(failed ? 1 : 0);
