// Reads an MCAP file with @mcap/core (Foxglove's reader, not ours) and checks it against what the writer
// says it wrote. Modes (exit 0 = the check holds, 1 = it does not, 2 = usage):
//   full FILE EXPECTED.json        indexed reader: statistics, per-channel counts, every message's topic,
//                                  log time and bytes; then the streaming reader to the footer (CRCs on)
//   truncated FILE EXPECTED.json MIN   a cut file: the indexed reader must refuse it; the streaming reader
//                                  must recover an exact prefix of the messages, at least MIN of them
//   recording FILE COUNT [LOG]     a vf2 recording: COUNT messages, all JSON, on the vf2 channels, zstd chunks
//   swap FILE A B                  a recording with a map swap: /vf2/map twice, A then B points, and the
//                                  log line of the swap
//   run FILE SUMMARY.json POINTS   a `vf2hil run` view.mcap: per channel the message count against the run's
//                                  ticks (summary.json; a snapshot every 34 ticks of 1 ms), and contents
//                                  spot-checked (13 frames, 8 capsules, the map's POINTS, time order)
//   coverage FILE SUMMARY.json     a `vf2hil run coverage-raster` view.mcap (issue 20): /vf2/coverage pictures
//                                  (foxglove.PointCloud, rgba uint8 fields) of summary.json's blast_voxels
//                                  voxels, each voxel's class never falling between pictures, the first
//                                  all "not blasted", the last agreeing with the last /vf2/state's counts
//   restricted FILE                a `vf2hil run restricted-panel` view.mcap: the restricted points in their
//                                  colour, no coverage voxels, the interlock's state in /vf2/state
// Every mode also checks the chunks' compression against EXPECTED.json's "compression" (full, truncated)
// or against zstd (recording, run): vf2 records compressed by default.
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import zstd from "@foxglove/wasm-zstd";
import { readFileSync } from "node:fs";

// zstd chunks are decompressed by Foxglove's own decompressor (libzstd compiled to WebAssembly), the one
// Foxglove Studio uses; the reader refuses a chunk whose compression has no handler.
await zstd.isLoaded;
const decompressHandlers = { zstd: (buffer, size) => zstd.decompress(buffer, Number(size)) };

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
  const reader = new McapStreamReader({ validateCrcs, decompressHandlers });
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
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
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
    const codecs = [...new Set(reader.chunkIndexes.map((c) => c.compression))];
    check(codecs.length === 1 && codecs[0] === expected.compression, `chunk compression ${JSON.stringify(codecs)}, expected "${expected.compression}"`);
    if (expected.compression !== "") {
      const stored = reader.chunkIndexes.reduce((a, c) => a + c.compressedSize, 0n), raw = reader.chunkIndexes.reduce((a, c) => a + c.uncompressedSize, 0n);
      check(stored < raw, `compressed chunks are smaller: ${stored} of ${raw} bytes`);
    }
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
      await McapIndexedReader.Initialize({ readable, decompressHandlers });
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
    check(reader.chunkIndexes.length > 0 && reader.chunkIndexes.every((c) => c.compression === "zstd"),
          `${reader.chunkIndexes.length} chunks, all zstd (${reader.chunkIndexes.reduce((a, c) => a + c.compressedSize, 0n)} of ${reader.chunkIndexes.reduce((a, c) => a + c.uncompressedSize, 0n)} bytes)`);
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
  } else if (mode === "swap") {
    const { reader, messages } = await indexed();
    check(reader.chunkIndexes.every((c) => c.compression === "zstd"), "zstd chunks");
    const maps = messages.filter((m) => m.topic === "/vf2/map").map((m) => JSON.parse(m.data)).map((c) => Buffer.from(c.data, "base64").length / c.point_stride);
    check(JSON.stringify(maps) === JSON.stringify([Number(arg3), Number(arg4)]), `maps recorded: ${JSON.stringify(maps)} points, expected [${arg3}, ${arg4}]`);
    const logs = messages.filter((m) => m.topic === "/vf2/log").map((m) => JSON.parse(m.data).message);
    check(logs.some((l) => l.includes("map swapped (generation 2)")), "the log records the swap");
  } else if (mode === "run") {
    // A `vf2hil run` view.mcap against the run's own summary.json (ticks of 1 ms).
    const ticks = Number(JSON.parse(readFileSync(arg3, "utf8")).ticks);
    check(ticks > 0, `summary.json: ${ticks} ticks`);
    const { reader, messages } = await indexed();
    check(reader.chunkIndexes.length > 0 && reader.chunkIndexes.every((c) => c.compression === "zstd"), `${reader.chunkIndexes.length} zstd chunks`);
    const per = new Map();
    for (const m of messages) per.set(m.topic, (per.get(m.topic) ?? 0) + 1);
    // The publisher queues a snapshot at the first tick and then at the first tick ≥ 33.333 ms after the
    // last one: every 34 ticks of 1 ms. Its clock starts at 0 or 1 ms: ±1.
    let expected = 0;
    for (let k = 0, next = 0; k < ticks; ++k) if (k >= next) { ++expected; next = k + 33.333333; }
    const snap = per.get("/vf2/state") ?? 0;
    check(Math.abs(snap - expected) <= 1, `/vf2/state: ${snap} messages for ${ticks} ticks (expected ${expected} ± 1: one per 34 ticks)`);
    for (const t of ["/vf2/tf", "/vf2/scene", "/vf2/timing", "/vf2/haptic"])
      check(per.get(t) === snap, `${t}: ${per.get(t)} messages, one per snapshot (${snap})`);
    check(per.get("/vf2/map") === 1, `/vf2/map: ${per.get("/vf2/map")} message(s) (the map once, no swap in this run)`);
    check((per.get("/vf2/log") ?? 0) >= 1, `/vf2/log: ${per.get("/vf2/log")} line(s)`);
    check(Number(reader.statistics?.messageCount) === messages.length, `statistics: ${reader.statistics?.messageCount} messages = ${messages.length} read`);
    const ordered = ["/vf2/state", "/vf2/tf"].every((t) => {
      const times = messages.filter((m) => m.topic === t).map((m) => m.logTime);
      return times.every((x, i) => i === 0 || x > times[i - 1]);
    });
    check(ordered, "log times strictly increasing per channel");
    const last = messages.filter((m) => m.topic === "/vf2/state").at(-1);
    check(last !== undefined && Math.abs(Number(last.logTime) / 1e6 - ticks) <= 35, `the last snapshot at ${last ? Number(last.logTime) / 1e6 : "?"} ms of ${ticks} ms`);
    const tf = JSON.parse(messages.find((m) => m.topic === "/vf2/tf").data);
    check(tf.transforms?.length === 13 && tf.transforms.every((x) => x.parent_frame_id !== undefined && x.translation && x.rotation),
          `/vf2/tf: ${tf.transforms?.length} frame transforms (13 frames, (3.4)) with translation and rotation`);
    const qnorm = tf.transforms.every((x) => Math.abs(Math.hypot(x.rotation.x, x.rotation.y, x.rotation.z, x.rotation.w) - 1) < 1e-6);
    check(qnorm, "every rotation a unit quaternion");
    const scene = JSON.parse(messages.filter((m) => m.topic === "/vf2/scene").at(-1).data);
    check(Array.isArray(scene.entities) && scene.entities.length > 0, `/vf2/scene: ${scene.entities?.length} entities`);
    const state = JSON.parse(last.data);
    check(Array.isArray(state.clearance_m) && state.clearance_m.length === 8, `/vf2/state: clearance of ${state.clearance_m?.length} capsules (8)`);
    const cloud = JSON.parse(messages.find((m) => m.topic === "/vf2/map").data);
    const n = Buffer.from(cloud.data, "base64").length / cloud.point_stride;
    check(n === Number(arg4), `/vf2/map: ${n} points (expected ${arg4})`);
  } else if (mode === "coverage" || mode === "restricted") {
    // channels.cpp coverage_colour / kRestrictedColour: the class of each point from its colour.
    const classOf = { "220,40,40": 0, "255,165,0": 1, "40,190,60": 2, "170,60,210": 3, "30,90,255": "restricted" };
    const { reader, messages } = await indexed();
    check(reader.chunkIndexes.every((c) => c.compression === "zstd"), "zstd chunks");
    const schema = [...reader.channelsById.values()].find((c) => c.topic === "/vf2/coverage");
    check(schema !== undefined && reader.schemasById.get(schema.schemaId)?.name === "foxglove.PointCloud", "/vf2/coverage is a foxglove.PointCloud channel");
    const pictures = messages.filter((m) => m.topic === "/vf2/coverage").map((m) => {
      const pc = JSON.parse(m.data);
      const raw = Buffer.from(pc.data, "base64");
      const off = Object.fromEntries(pc.fields.map((f) => [f.name, f]));
      const fieldsOk = ["red", "green", "blue", "alpha"].every((k) => off[k]?.type === 1) && ["x", "y", "z"].every((k) => off[k]?.type === 7);
      const cls = [];
      for (let b = 0; b + pc.point_stride <= raw.length; b += pc.point_stride)
        cls.push(classOf[[raw[b + off.red.offset], raw[b + off.green.offset], raw[b + off.blue.offset]].join(",")]);
      return { logTime: m.logTime, stride: pc.point_stride, fieldsOk, cls };
    });
    // Coverage changes while blasting: several pictures; the restricted points alone never change: one.
    check(mode === "coverage" ? pictures.length >= 2 : pictures.length === 1, `/vf2/coverage: ${pictures.length} picture(s)`);
    check(pictures.every((p) => p.stride === 16 && p.fieldsOk), "each picture: 16-byte points, x y z float32, red green blue alpha uint8");
    check(pictures.every((p) => p.cls.every((c) => c !== undefined)), "every point has one of the documented colours");
    const states = messages.filter((m) => m.topic === "/vf2/state").map((m) => JSON.parse(m.data));
    const last = states.at(-1);
    if (mode === "coverage") {
      const voxels = Number(JSON.parse(readFileSync(arg3, "utf8")).blast_voxels);
      check(pictures.every((p) => p.cls.length === voxels && p.cls.every((c) => c !== "restricted")),
            `every picture has the run's ${voxels} blast voxels (summary.json blast_voxels) and no restricted point`);
      const firstState = states[0];
      check(firstState.coverage.blasted === 0, `the first snapshot: nothing blasted yet (${JSON.stringify(firstState.coverage)})`);
      let falls = 0;
      for (let i = 1; i < pictures.length; ++i) pictures[i].cls.forEach((c, v) => { if (c < pictures[i - 1].cls[v]) ++falls; });
      check(falls === 0, `no voxel's class falls between consecutive pictures (${falls} falls)`);
      const fin = pictures.at(-1).cls;
      const blasted = fin.filter((c) => c >= 2).length, over = fin.filter((c) => c === 3).length;
      check(blasted > 0, `the last picture: ${blasted} voxels blasted, ${over} over-blasted, ${fin.filter((c) => c === 1).length} under target`);
      const summary = JSON.parse(readFileSync(arg3, "utf8"));
      check(blasted === Number(summary.controller_blasted_voxels) && over === Number(summary.controller_over_blasted_voxels),
            `the last picture's counts = the control task's at the end (summary.json: ${summary.controller_blasted_voxels} blasted, ${summary.controller_over_blasted_voxels} over-blasted)`);
      // A picture is stamped with the newest snapshot the tick had published when its bytes were read: never
      // behind the last recorded snapshot at or before its stamp, and pictures in time order.
      const stateTimes = messages.filter((m) => m.topic === "/vf2/state").map((m) => [m.logTime, JSON.parse(m.data)]);
      let behind = 0, unordered = 0;
      pictures.forEach((p, i) => {
        if (i > 0 && p.logTime < pictures[i - 1].logTime) ++unordered;
        let st = null;
        for (const [t, s] of stateTimes) if (t <= p.logTime) st = s; else break;
        if (st && (p.cls.filter((c) => c >= 2).length < st.coverage.blasted || p.cls.filter((c) => c === 3).length < st.coverage.over_blasted)) ++behind;
      });
      check(unordered === 0 && behind === 0, `pictures in time order (${unordered} out of order), none behind the snapshot before its stamp (${behind} behind)`);
      check(last.coverage.voxels === voxels && Math.abs(last.coverage.fraction - last.coverage.blasted / voxels) < 1e-12,
            `the last /vf2/state: fraction ${last.coverage.fraction} = ${last.coverage.blasted} / ${voxels}`);
      const fr = states.map((s) => s.coverage.fraction);
      check(fr.every((f, i) => f !== null && (i === 0 || f >= fr[i - 1])), "/vf2/state: the coverage fraction is measured in every snapshot and never falls");
    } else {
      const n = pictures[0].cls.length;
      check(n > 0 && pictures.every((p) => p.cls.length === n && p.cls.every((c) => c === "restricted")),
            `every picture: the ${n} restricted points in their colour, no coverage voxel`);
      check(states.every((s) => s.coverage.fraction === null), "/vf2/state: coverage not measured (null) without a blast surface");
      check(states.some((s) => s.blast_interlock.restricted_distance_m !== null), "/vf2/state: the interlock's restricted distance is measured");
      const trips = last.blast_interlock.trips;
      const summaryTrips = arg3 ? Number(JSON.parse(readFileSync(arg3, "utf8")).valve_interlock_trips) : NaN;
      check(trips > 0 && (Number.isNaN(summaryTrips) || trips === summaryTrips), `/vf2/state: ${trips} interlock trip(s) (summary.json: ${summaryTrips})`);
      check(states.some((s) => s.blast_interlock.holding), "/vf2/state: a snapshot with the interlock holding the valve shut");
    }
  } else {
    console.error(`unknown mode ${mode}`);
    process.exit(2);
  }
} catch (e) {
  check(false, `the reader refused the file: ${e.message ?? e}`);
}
process.exit(failed ? 1 : 0);
