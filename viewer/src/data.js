// The page's data: the replay JSON written by io/view/replay_page.cc and the live frames of
// io/view/frame.h. Nothing here draws.

export const STATUS_NAMES = ['ok', 'crashed', 'out_of_bounds', 'non_finite'];

export function decodeBase64(text) {
  const binary = atob(text);
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
  return bytes;
}

// "#t=3&report&select=cf2&size=800x450" -> {t: 3, report: true, select: 'cf2', size: [800, 450]}
export function parseHash(hash) {
  const options = { report: false };
  for (const part of hash.replace(/^#/, '').split('&')) {
    if (!part) continue;
    const [key, value] = part.split('=');
    if (key === 't') options.t = Number(value);
    else if (key === 'report') options.report = true;
    else if (key === 'bench') options.bench = Number(value) || 100;
    else if (key === 'select') options.select = decodeURIComponent(value || '');
    else if (key === 'size') {
      const [w, h] = (value || '').split('x').map(Number);
      if (w > 0 && h > 0) options.size = [w, h];
    }
  }
  return options;
}

// A binary frame (io/view/frame.h): a 48-byte header, then 32 bytes per vehicle.
export const FRAME_MAGIC = 0x56534643;  // "CFSV" read as a little-endian u32
export function parseFrame(buffer, expectedCount) {
  const view = new DataView(buffer);
  if (buffer.byteLength < 48 || view.getUint32(0, true) !== FRAME_MAGIC) throw new Error('not a cfswarm frame');
  const version = view.getUint16(4, true);
  const headerBytes = view.getUint16(6, true);
  const n = view.getUint32(8, true);
  if (version !== 1) throw new Error(`frame version ${version}, this page reads 1`);
  if (n !== expectedCount || buffer.byteLength < headerBytes + 32 * n) throw new Error(`frame of ${n} vehicles, expected ${expectedCount}`);
  const frame = {
    seq: view.getUint32(12, true),
    tick: Number(view.getBigUint64(16, true)),
    t: view.getFloat64(24, true),
    rtf: view.getFloat64(32, true),
    contacts: view.getUint32(40, true),
    crashes: view.getUint32(44, true),
    pos: new Float32Array(3 * n),
    quat: new Float32Array(4 * n),
    status: new Uint8Array(n),
  };
  for (let i = 0; i < n; ++i) {
    const o = headerBytes + 32 * i;
    for (let k = 0; k < 3; ++k) frame.pos[3 * i + k] = view.getFloat32(o + 4 * k, true);
    for (let k = 0; k < 4; ++k) frame.quat[4 * i + k] = view.getFloat32(o + 12 + 4 * k, true);
    frame.status[i] = view.getUint8(o + 28);
  }
  return frame;
}

// The replay: frames at data.times (s), positions float32 [frame][vehicle][xyz], attitudes int16
// [frame][vehicle][wxyz] / 32767, status uint8 [frame][vehicle].
export class ReplayData {
  constructor(data) {
    this.n = data.ids.length;
    this.times = Float64Array.from(data.times);
    this.frames = this.times.length;
    this.pos = new Float32Array(decodeBase64(data.pos).buffer);
    this.quat = new Int16Array(decodeBase64(data.quat).buffer);
    this.status = decodeBase64(data.status);
    if (this.pos.length !== this.frames * this.n * 3 || this.quat.length !== this.frames * this.n * 4 ||
        this.status.length !== this.frames * this.n) {
      throw new Error('the page data is inconsistent (frames, vehicles and arrays disagree)');
    }
    const c = data.contacts || { t: [] };
    this.contacts = {
      count: c.t.length,
      t: Float64Array.from(c.t),
      a: c.a || [], b: c.b || [],
      crash: Uint8Array.from(c.crash || []),
      p: c.p ? new Float32Array(decodeBase64(c.p).buffer) : new Float32Array(0),
      crashes: (c.crash || []).reduce((s, x) => s + x, 0),
      firstAfter: (t) => {  // first contact at or after t
        let lo = 0, hi = c.t.length;
        while (lo < hi) { const mid = (lo + hi) >> 1; if (c.t[mid] < t) lo = mid + 1; else hi = mid; }
        return lo;
      },
    };
  }

  startTime() { return this.frames > 0 ? this.times[0] : 0; }
  endTime() { return this.frames > 0 ? this.times[this.frames - 1] : 0; }

  // The last frame at or before t (0 before the first).
  frameAt(t) {
    let lo = 0, hi = this.frames - 1;
    if (t <= this.times[0]) return 0;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (this.times[mid] <= t) lo = mid; else hi = mid - 1;
    }
    return lo;
  }

  positions(k) { return this.pos.subarray(k * this.n * 3, (k + 1) * this.n * 3); }

  // Poses at time t: positions interpolated linearly between frames, attitudes normalised
  // linearly (nlerp), the status of the frame at or before t. Exact at the frames' times.
  poseAt(t, pos, quat, status) {
    const n = this.n;
    const k = this.frameAt(t);
    const k2 = Math.min(k + 1, this.frames - 1);
    const span = this.times[k2] - this.times[k];
    const a = span > 0 ? Math.min(1, Math.max(0, (t - this.times[k]) / span)) : 0;
    for (let i = 0; i < 3 * n; ++i) {
      const p0 = this.pos[k * 3 * n + i], p1 = this.pos[k2 * 3 * n + i];
      pos[i] = a === 0 ? p0 : p0 + a * (p1 - p0);
    }
    for (let i = 0; i < n; ++i) {
      const o0 = (k * n + i) * 4, o1 = (k2 * n + i) * 4;
      let dot = 0;
      for (let j = 0; j < 4; ++j) dot += this.quat[o0 + j] * this.quat[o1 + j];
      const sign = dot < 0 ? -1 : 1;
      let norm = 0;
      for (let j = 0; j < 4; ++j) {
        const q = (1 - a) * this.quat[o0 + j] + a * sign * this.quat[o1 + j];
        quat[4 * i + j] = q;
        norm += q * q;
      }
      norm = Math.sqrt(norm) || 1;
      for (let j = 0; j < 4; ++j) quat[4 * i + j] /= norm;
      status[i] = this.status[k * n + i];
    }
  }

  // Velocity of vehicle i around t from the neighbouring frames (m/s), or null.
  velocity(t, i) {
    if (this.frames < 2) return null;
    const k = Math.min(this.frameAt(t), this.frames - 2);
    const dt = this.times[k + 1] - this.times[k];
    if (!(dt > 0)) return null;
    const a = (k * this.n + i) * 3, b = ((k + 1) * this.n + i) * 3;
    return [0, 1, 2].map((j) => (this.pos[b + j] - this.pos[a + j]) / dt);
  }

  // Bounds of every position of the run: {min: [x, y, z], max: [x, y, z]}.
  extent() {
    const min = [Infinity, Infinity, 0], max = [-Infinity, -Infinity, 1];
    for (let i = 0; i < this.pos.length; i += 3) {
      for (let j = 0; j < 3; ++j) {
        const v = this.pos[i + j];
        if (!Number.isFinite(v)) continue;
        if (v < min[j]) min[j] = v;
        if (v > max[j]) max[j] = v;
      }
    }
    if (!(min[0] <= max[0])) { min[0] = min[1] = -1; max[0] = max[1] = 1; }
    return { min, max };
  }
}
