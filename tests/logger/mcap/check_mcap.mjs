// Reads an MCAP file written by `fzm log export --mcap` with the official
// libraries (@mcap/core indexed and streaming readers, with CRC checks) and
// decodes every message with @foxglove/omgidl-serialization from the omgidl
// schema stored in the file; compares each with the expected values.
//
//   node check_mcap.mjs FILE.mcap EXPECTED.json
// EXPECTED.json: {"<topic>": [{"log_time": "<ns>", "value": {...}}, ...]}
// with integers as strings (64-bit safe), floats as numbers or
// "inf"/"-inf"/"nan", enums as their index. Exit 0 only if all match.
import { readFileSync } from "node:fs";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import omgidlParser from "@foxglove/omgidl-parser";
import omgidlSerialization from "@foxglove/omgidl-serialization";

const { parseIDL } = omgidlParser;
const { MessageReader } = omgidlSerialization;

const [mcapPath, expectedPath] = process.argv.slice(2);
const bytes = new Uint8Array(readFileSync(mcapPath));
const expected = JSON.parse(readFileSync(expectedPath, "utf8"));
let failures = 0;
const fail = (msg) => {
  if (failures++ < 20) console.error("MISMATCH " + msg);
};

function same(exp, act, path) {
  if (Array.isArray(exp)) {
    const arr = ArrayBuffer.isView(act) || Array.isArray(act) ? Array.from(act) : null;
    if (arr === null) return fail(`${path}: expected a sequence, got ${typeof act}`);
    if (arr.length !== exp.length) return fail(`${path}: length ${arr.length} != ${exp.length}`);
    exp.forEach((e, i) => same(e, arr[i], `${path}[${i}]`));
  } else if (exp !== null && typeof exp === "object") {
    if (act === null || typeof act !== "object") return fail(`${path}: expected a struct`);
    const keys = Object.keys(exp);
    for (const k of keys) same(exp[k], act[k], `${path}.${k}`);
    for (const k of Object.keys(act)) if (!keys.includes(k)) fail(`${path}: unexpected member ${k}`);
  } else if (typeof exp === "string" && /^-?\d+$/.test(exp) && (typeof act === "bigint" || typeof act === "number")) {
    if (BigInt(exp) !== BigInt(act)) fail(`${path}: ${act} != ${exp}`);
  } else if (exp === "inf" || exp === "-inf" || exp === "nan") {
    const ok = exp === "nan" ? Number.isNaN(act) : act === (exp === "inf" ? Infinity : -Infinity);
    if (!ok) fail(`${path}: ${act} != ${exp}`);
  } else if (typeof exp === "number") {
    if (typeof act !== "number" || act !== exp) fail(`${path}: ${act} != ${exp}`);
  } else if (exp !== act) {
    fail(`${path}: ${JSON.stringify(act)} != ${JSON.stringify(exp)}`);
  }
}

const decoders = new Map();
function decoderFor(schema) {
  if (!decoders.has(schema.id)) {
    if (schema.encoding !== "omgidl") throw new Error(`schema ${schema.name}: encoding ${schema.encoding}`);
    const definitions = parseIDL(new TextDecoder().decode(schema.data));
    decoders.set(schema.id, new MessageReader(schema.name, definitions));
  }
  return decoders.get(schema.id);
}

// 1. Indexed reading through the summary (chunk indexes, statistics).
const readable = {
  size: async () => BigInt(bytes.byteLength),
  read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
};
const indexed = await McapIndexedReader.Initialize({ readable });
const seen = {};
for await (const msg of indexed.readMessages()) {
  const channel = indexed.channelsById.get(msg.channelId);
  const schema = indexed.schemasById.get(channel.schemaId);
  if (channel.messageEncoding !== "cdr") fail(`${channel.topic}: message encoding ${channel.messageEncoding}`);
  const list = (seen[channel.topic] ??= []);
  const exp = (expected[channel.topic] ?? [])[list.length];
  list.push(msg);
  if (exp === undefined) {
    fail(`${channel.topic}: more messages than published`);
    continue;
  }
  if (BigInt(exp.log_time) !== msg.logTime) fail(`${channel.topic}#${list.length}: log time ${msg.logTime}`);
  same(exp.value, decoderFor(schema).readMessage(msg.data), `${channel.topic}#${list.length}`);
}
for (const [topic, list] of Object.entries(expected)) {
  const n = (seen[topic] ?? []).length;
  if (n !== list.length) fail(`${topic}: ${n} messages read, ${list.length} published`);
}
const total = Object.values(expected).reduce((a, l) => a + l.length, 0);
if (indexed.statistics === undefined || indexed.statistics.messageCount !== BigInt(total)) {
  fail(`statistics: ${indexed.statistics?.messageCount} messages, ${total} expected`);
}

// 2. Streaming reading of every record, validating every CRC.
const stream = new McapStreamReader({ validateCrcs: true });
stream.append(bytes);
let streamed = 0;
let footer = false;
for (let rec; (rec = stream.nextRecord()) !== undefined; ) {
  if (rec.type === "Message") streamed++;
  if (rec.type === "Footer") footer = true;
}
if (!stream.done()) fail("stream reader did not reach the end magic");
if (!footer) fail("no footer");
if (streamed !== total) fail(`stream reader: ${streamed} messages, ${total} expected`);

if (failures > 0) {
  console.error(`${failures} mismatches`);
  process.exit(1);
}
console.log(`ok: ${total} messages on ${Object.keys(expected).length} topics decoded by the official readers`);
