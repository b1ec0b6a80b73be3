// Reads the binary little-endian PLY files the server writes: cloud.ply (float x, y, z, int
// observations), dense_cloud.ply (float x, y, z, nx, ny, nz) and mesh.ply (the same vertices
// and a face element of uchar-counted int vertex_indices); also any binary_little_endian
// vertex layout of float/int/uchar/... properties, with the vertex element first.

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

function findHeaderEnd(bytes) {
  const marker = 'end_header\n';
  for (let i = 0; i + marker.length <= Math.min(bytes.length, 65536); i++) {
    let match = true;
    for (let j = 0; j < marker.length && match; j++) match = bytes[i + j] === marker.charCodeAt(j);
    if (match) return i + marker.length;
  }
  throw new Error('PLY: no end_header');
}

/** The header's elements in order: [{name, count, props: [{name, type, offset} | {name, list: [countType, itemType]}]}]. */
function parseHeader(lines) {
  if (lines[0].trim() !== 'ply') throw new Error('PLY: missing magic');
  if (!lines.some((l) => l.startsWith('format binary_little_endian'))) {
    throw new Error('PLY: only binary_little_endian is supported');
  }
  const elements = [];
  for (const line of lines) {
    const words = line.trim().split(/\s+/);
    if (words[0] === 'element') {
      elements.push({ name: words[1], count: Number(words[2]), props: [], stride: 0 });
    } else if (words[0] === 'property' && elements.length) {
      const element = elements[elements.length - 1];
      if (words[1] === 'list') {
        if (!(words[2] in SIZES) || !(words[3] in SIZES)) throw new Error(`PLY: unsupported list type ${words[2]} ${words[3]}`);
        element.props.push({ name: words[4], list: [words[2], words[3]] });
      } else {
        if (!(words[1] in SIZES)) throw new Error(`PLY: unsupported property type ${words[1]}`);
        element.props.push({ name: words[2], type: words[1], offset: element.stride });
        element.stride += SIZES[words[1]];
      }
    }
  }
  return elements;
}

/** Triangle indices of a face element of one vertex_indices list (polygons fanned); stops at the data's end. */
function readFaces(view, at, face, vertexCount) {
  const list = face.props.find((p) => p.list && (p.name === 'vertex_indices' || p.name === 'vertex_index'));
  if (!list || face.props.length !== 1) return new Uint32Array(0);
  const [countType, itemType] = list.list;
  const indices = [];
  for (let f = 0; f < face.count; f++) {
    if (at + SIZES[countType] > view.byteLength) break;
    const n = view[READERS[countType]](at, true);
    at += SIZES[countType];
    if (at + n * SIZES[itemType] > view.byteLength) break;
    const corners = [];
    for (let k = 0; k < n; k++, at += SIZES[itemType]) corners.push(view[READERS[itemType]](at, true));
    if (corners.some((c) => c < 0 || c >= vertexCount)) throw new Error('PLY: face index out of range');
    for (let k = 1; k + 1 < n; k++) indices.push(corners[0], corners[k], corners[k + 1]);
  }
  return Uint32Array.from(indices);
}

/**
 * Returns {count, positions: Float32Array(3n), observations: Int32Array(n) | null,
 * normals: Float32Array(3n) | null, indices: Uint32Array (triangles) | null}.
 */
export function parsePly(buffer) {
  const bytes = new Uint8Array(buffer);
  const headerEnd = findHeaderEnd(bytes);
  const elements = parseHeader(new TextDecoder().decode(bytes.subarray(0, headerEnd)).split('\n'));
  const vertex = elements[0];
  if (!vertex || vertex.name !== 'vertex') throw new Error('PLY: the first element must be vertex');
  if (vertex.props.some((p) => p.list)) throw new Error('PLY: list properties in vertex are not supported');
  const find = (name) => vertex.props.find((p) => p.name === name);
  const [px, py, pz, po, nx, ny, nz] = ['x', 'y', 'z', 'observations', 'nx', 'ny', 'nz'].map(find);
  if (!px || !py || !pz) throw new Error('PLY: vertex needs x, y, z');
  const stride = Math.max(vertex.stride, 1);
  const count = Math.min(vertex.count, Math.floor((bytes.length - headerEnd) / stride));
  const view = new DataView(buffer, headerEnd);
  const read = (p, at) => view[READERS[p.type]](at + p.offset, true);
  const positions = new Float32Array(count * 3);
  const observations = po ? new Int32Array(count) : null;
  const normals = nx && ny && nz ? new Float32Array(count * 3) : null;
  for (let i = 0, at = 0; i < count; i++, at += stride) {
    positions[3 * i] = read(px, at);
    positions[3 * i + 1] = read(py, at);
    positions[3 * i + 2] = read(pz, at);
    if (po) observations[i] = read(po, at);
    if (normals) {
      normals[3 * i] = read(nx, at);
      normals[3 * i + 1] = read(ny, at);
      normals[3 * i + 2] = read(nz, at);
    }
  }
  const face = elements[1];
  const indices = face && face.name === 'face' && count === vertex.count
    ? readFaces(view, count * stride, face, count) : null;
  return { count, positions, observations, normals, indices };
}
