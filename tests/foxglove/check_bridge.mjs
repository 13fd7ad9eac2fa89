// A Foxglove WebSocket client that checks fzm-foxglove with Foxglove's own
// libraries: it connects with @foxglove/ws-protocol (over `ws` under Node),
// subscribes to every advertised channel, decodes every CDR sample with
// @foxglove/omgidl-serialization from the advertised omgidl schema, and
// validates every scene sample (JSON) against @foxglove/schemas' JSON Schema
// (the advertised schema must be that one, too).
//
//   node check_bridge.mjs --url ws://127.0.0.1:PORT [--expect TOPIC]... [--entity ID]...
//                         [--until-clock-end] [--timeout S]
//
// Prints "subscribed" once every channel is subscribed, then, when the
// clock's last sample (running: false) has come and 1 s more has passed, or
// at the timeout, a JSON report. Exit 0 only if every sample decoded and
// validated, every --expect topic had a sample, every --entity id was seen
// in the scene and the scan had points; 1 otherwise.
import WebSocket from "ws";
import Ajv from "ajv";
import wsProtocol from "@foxglove/ws-protocol";
import omgidlParser from "@foxglove/omgidl-parser";
import omgidlSerialization from "@foxglove/omgidl-serialization";
import schemas from "@foxglove/schemas/jsonschema.js";
import { isDeepStrictEqual } from "node:util";

const { FoxgloveClient } = wsProtocol;
const { parseIDL } = omgidlParser;
const { MessageReader } = omgidlSerialization;

const args = { expect: [], entity: [], untilClockEnd: false, timeout: 120, url: "" };
for (let i = 2; i < process.argv.length; ++i) {
  const a = process.argv[i];
  if (a === "--url") args.url = process.argv[++i];
  else if (a === "--expect") args.expect.push(process.argv[++i]);
  else if (a === "--entity") args.entity.push(process.argv[++i]);
  else if (a === "--until-clock-end") args.untilClockEnd = true;
  else if (a === "--timeout") args.timeout = Number(process.argv[++i]);
  else {
    console.error(`check_bridge: unknown argument ${a}`);
    process.exit(2);
  }
}

const errors = [];
const error = (m) => {
  if (errors.length < 50) errors.push(m);
};
const counts = {};        // topic -> samples decoded
const steps = {};         // topic -> {first, last, distinct}: the `step` members seen
const channels = new Map(); // channel id -> {topic, decode}
const bySubscription = new Map();
const entities = new Set();
let serverInfo = null;
let scanPoints = 0;
let clockEnded = false;
let finished = false;

const ajv = new Ajv({ allErrors: true, strict: false });
const validators = {
  "foxglove.SceneUpdate": { schema: schemas.SceneUpdate, validate: ajv.compile(schemas.SceneUpdate) },
  "foxglove.PointCloud": { schema: schemas.PointCloud, validate: ajv.compile(schemas.PointCloud) },
};

function decoderFor(ch) {
  if (ch.encoding === "cdr") {
    if (ch.schemaEncoding !== "omgidl") throw new Error(`schemaEncoding ${ch.schemaEncoding}`);
    const reader = new MessageReader(ch.schemaName, parseIDL(ch.schema));
    return (data) => reader.readMessage(data);
  }
  if (ch.encoding === "json") {
    const v = validators[ch.schemaName];
    if (v === undefined) throw new Error(`no @foxglove/schemas schema named ${ch.schemaName}`);
    if (ch.schemaEncoding !== "jsonschema") throw new Error(`schemaEncoding ${ch.schemaEncoding}`);
    if (!isDeepStrictEqual(JSON.parse(ch.schema), v.schema))
      throw new Error(`the advertised schema is not @foxglove/schemas' ${ch.schemaName}`);
    return (data) => {
      const msg = JSON.parse(new TextDecoder().decode(data));
      if (!v.validate(msg)) throw new Error(ajv.errorsText(v.validate.errors));
      return msg;
    };
  }
  throw new Error(`encoding ${ch.encoding}`);
}

const client = new FoxgloveClient({
  ws: new WebSocket(args.url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]),
});
client.on("error", (e) => error(`client error: ${e?.message ?? e}`));
client.on("close", () => finish("connection closed"));
client.on("status", (s) => error(`server status ${s.level}: ${s.message}`));
client.on("serverInfo", (info) => {
  serverInfo = info;
});
client.on("advertise", (advertised) => {
  for (const ch of advertised) {
    try {
      channels.set(ch.id, { topic: ch.topic, decode: decoderFor(ch) });
    } catch (e) {
      error(`${ch.topic}: ${e.message}`);
      continue;
    }
    counts[ch.topic] = counts[ch.topic] ?? 0;
    bySubscription.set(client.subscribe(ch.id), ch.id);
  }
  console.log("subscribed");
});
client.on("message", ({ subscriptionId, data }) => {
  const ch = channels.get(bySubscription.get(subscriptionId));
  if (ch === undefined) return error(`message for unknown subscription ${subscriptionId}`);
  let msg;
  try {
    msg = ch.decode(data);
  } catch (e) {
    return error(`${ch.topic}: ${e.message}`);
  }
  counts[ch.topic] += 1;
  if (msg !== null && typeof msg === "object" && msg.step !== undefined) {
    const k = Number(msg.step);
    const s = (steps[ch.topic] = steps[ch.topic] ?? { first: k, last: k, seen: new Set() });
    s.first = Math.min(s.first, k);
    s.last = Math.max(s.last, k);
    s.seen.add(k);
  }
  if (ch.topic === "foxglove/scene") for (const e of msg.entities) entities.add(e.id);
  if (ch.topic === "foxglove/scan") scanPoints = Math.max(scanPoints, Buffer.from(msg.data, "base64").length / msg.point_stride);
  if (ch.topic === "fzm/sim/clock" && msg.running === false && !clockEnded) {
    clockEnded = true;
    if (args.untilClockEnd) setTimeout(() => finish("clock ended"), 1000);
  }
});

const timer = setTimeout(() => finish("timeout"), args.timeout * 1000);

function finish(why) {
  if (finished) return;
  finished = true;
  clearTimeout(timer);
  if (serverInfo === null) error("no serverInfo");
  if (args.untilClockEnd && !clockEnded) error(`ended (${why}) before the clock's last sample`);
  for (const t of args.expect) if (!(counts[t] > 0)) error(`no sample on ${t}`);
  for (const id of args.entity) if (!entities.has(id)) error(`no scene entity ${id}`);
  if (args.entity.length > 0 && scanPoints === 0) error("no scan point");
  const stepRanges = {};
  for (const [t, s] of Object.entries(steps)) {
    const missing = [];
    for (let k = s.first; k <= s.last && missing.length < 20; ++k) if (!s.seen.has(k)) missing.push(k);
    stepRanges[t] = { first: s.first, last: s.last, distinct: s.seen.size, missing };
  }
  console.log(JSON.stringify({ why, server: serverInfo?.name, channels: channels.size, counts, steps: stepRanges,
                               entities: [...entities].sort(), scanPoints, errors }, null, 1));
  try {
    client.close();
  } catch {}
  process.exit(errors.length === 0 ? 0 : 1);
}
