// Reads the binary little-endian PLY the server writes (float x, y, z, int observations) and
// also any binary_little_endian vertex layout of float/int/uchar/... properties.

const SIZES = {
  char: 1, uchar: 1, int8: 1, uint8: 1, short: 2, ushort: 2, int16: 2, uint16: 2,
  int: 4, uint: 4, int32: 4, uint32: 4, float: 4, float32: 4, double: 8, float64: 8,
};
const READERS = {
  char: 'getInt8', int8: 'getInt8', uchar: 'getUint8', uint8: 'getUint8',
  short: 'getInt16', int16: 'getInt16', ushort: 'getUint16', uint16: 'getUint16',
  int: 'getInt32', int32: 'getInt32', uint: 'getUint32', uint32: 'getUint32',
  float: 'getFloat32', float32: 'getFloat32', double: 'getFloat64', float64: 'getFloat64',
};

/** Returns {count, positions: Float32Array(3n), observations: Int32Array(n) | null}. */
export function parsePly(buffer) {
  const bytes = new Uint8Array(buffer);
  const marker = 'end_header\n';
  let headerEnd = -1;
  for (let i = 0; i + marker.length <= Math.min(bytes.length, 65536); i++) {
    let match = true;
    for (let j = 0; j < marker.length && match; j++) match = bytes[i + j] === marker.charCodeAt(j);
    if (match) { headerEnd = i + marker.length; break; }
  }
  if (headerEnd < 0) throw new Error('PLY: no end_header');
  const header = new TextDecoder().decode(bytes.subarray(0, headerEnd)).split('\n');
  if (header[0].trim() !== 'ply') throw new Error('PLY: missing magic');
  if (!header.some((l) => l.startsWith('format binary_little_endian'))) {
    throw new Error('PLY: only binary_little_endian is supported');
  }
  let count = 0;
  let inVertex = false;
  const props = [];
  let stride = 0;
  for (const line of header) {
    const words = line.trim().split(/\s+/);
    if (words[0] === 'element') {
      inVertex = words[1] === 'vertex';
      if (inVertex) count = Number(words[2]);
    } else if (words[0] === 'property' && inVertex) {
      if (!(words[1] in SIZES)) throw new Error(`PLY: unsupported property type ${words[1]}`);
      props.push({ name: words[2], type: words[1], offset: stride });
      stride += SIZES[words[1]];
    }
  }
  const find = (name) => props.find((p) => p.name === name);
  const [px, py, pz, po] = ['x', 'y', 'z', 'observations'].map(find);
  if (!px || !py || !pz) throw new Error('PLY: vertex needs x, y, z');
  const available = Math.floor((bytes.length - headerEnd) / Math.max(stride, 1));
  count = Math.min(count, available);
  const view = new DataView(buffer, headerEnd);
  const positions = new Float32Array(count * 3);
  const observations = po ? new Int32Array(count) : null;
  for (let i = 0, at = 0; i < count; i++, at += stride) {
    positions[3 * i] = view[READERS[px.type]](at + px.offset, true);
    positions[3 * i + 1] = view[READERS[py.type]](at + py.offset, true);
    positions[3 * i + 2] = view[READERS[pz.type]](at + pz.offset, true);
    if (po) observations[i] = view[READERS[po.type]](at + po.offset, true);
  }
  return { count, positions, observations };
}
