// Parsers for the text artifacts: TUM trajectories, metrics.csv and nbvs.csv.

/** TUM lines `t x y z qx qy qz qw` -> [{t, x, y, z}]. */
export function parseTum(text) {
  const out = [];
  for (const line of text.split('\n')) {
    if (!line || line.startsWith('#')) continue;
    const v = line.trim().split(/\s+/).map(Number);
    if (v.length >= 4 && v.every(Number.isFinite)) out.push({ t: v[0], x: v[1], y: v[2], z: v[3] });
  }
  return out;
}

/** CSV with a header line -> array of objects; numeric-looking cells become numbers. */
export function parseCsv(text) {
  const lines = text.split('\n').filter((l) => l.trim() !== '');
  if (lines.length === 0) return [];
  const names = lines[0].split(',').map((s) => s.trim());
  return lines.slice(1).map((line) => {
    const cells = line.split(',');
    const row = {};
    names.forEach((name, i) => {
      const cell = (cells[i] ?? '').trim();
      const number = Number(cell);
      row[name] = cell !== '' && Number.isFinite(number) ? number : cell;
    });
    return row;
  });
}

/** nbvs.csv rows -> the NBV shape of nbv_plan events: {round, position_m, yaw_deg, pitch_deg}. */
export function nbvsFromCsv(rows) {
  return rows.map((r) => ({
    round: r.round,
    position_m: { x: r.x_m, y: r.y_m, z: r.z_m },
    yaw_deg: r.yaw_deg,
    pitch_deg: r.pitch_deg,
  }));
}
