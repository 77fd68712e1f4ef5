//! VTK XML unstructured grids (`.vtu`) with one vertex cell per particle, and the `.pvd`
//! collection that lists them by time. The arrays are appended in base64, each block (its
//! UInt64 byte count, then the data) encoded on its own as VTK's own writer does: raw
//! appended data is valid VTK too, but meshio 5.3 rewrites raw offsets in place and mixes
//! up arrays whenever a rewritten offset equals a later one (every particle count that is a
//! multiple of 3). Base64 is read alike by VTK (ParaView, pyvista) and meshio.

use crate::particles::Particles;
use std::fmt::Write as _;
use std::path::Path;

/// Writes the particles' output fields (state and derived) to `path`. Vectors are padded
/// to 3 components in 2-D, as VTK expects.
pub fn write(path: &Path, particles: &Particles, dim: usize, time: f64) -> std::io::Result<()> {
    let f = &particles.fields;
    let n = f.len();
    let mut xml = String::new();
    let mut blob = String::new();
    let mut arrays = String::new();
    let append = |blob: &mut String, bytes: &[u8]| -> usize {
        let offset = blob.len();
        let mut block = Vec::with_capacity(8 + bytes.len());
        block.extend_from_slice(&(bytes.len() as u64).to_le_bytes());
        block.extend_from_slice(bytes);
        base64(&block, blob);
        offset
    };
    let padded = |data: &[f64], comps: usize| -> Vec<u8> {
        let out = if comps == 1 { 1 } else { 3 };
        let mut bytes = Vec::with_capacity(n * out * 8);
        for i in 0..n {
            for k in 0..out {
                let v = if k < comps { data[i * comps + k] } else { 0.0 };
                bytes.extend_from_slice(&v.to_le_bytes());
            }
        }
        bytes
    };
    let core = particles.core;
    for (idx, field) in f.real.iter().enumerate() {
        if !field.role.written() || idx == core.x.0 {
            continue;
        }
        let comps = if field.comps == 1 { 1 } else { 3 };
        let off = append(&mut blob, &padded(&field.data, field.comps));
        let _ = writeln!(
            arrays,
            r#"        <DataArray type="Float64" Name="{}" NumberOfComponents="{comps}" format="appended" offset="{off}"/>"#,
            field.name
        );
    }
    for field in f.int.iter().filter(|f| f.role.written()) {
        let bytes: Vec<u8> = field.data.iter().flat_map(|v| v.to_le_bytes()).collect();
        let off = append(&mut blob, &bytes);
        let _ = writeln!(
            arrays,
            r#"        <DataArray type="UInt32" Name="{}" NumberOfComponents="1" format="appended" offset="{off}"/>"#,
            field.name
        );
    }
    let points_off = append(&mut blob, &padded(f.scalar(core.x), dim));
    let conn: Vec<u8> = (0..n as u64).flat_map(|i| i.to_le_bytes()).collect();
    let conn_off = append(&mut blob, &conn);
    let offs: Vec<u8> = (1..=n as u64).flat_map(|i| i.to_le_bytes()).collect();
    let offs_off = append(&mut blob, &offs);
    let types = vec![1u8; n];
    let types_off = append(&mut blob, &types);

    let _ = write!(
        xml,
        r#"<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64">
  <UnstructuredGrid>
    <FieldData>
      <DataArray type="Float64" Name="TimeValue" NumberOfTuples="1" format="ascii">{time:e}</DataArray>
    </FieldData>
    <Piece NumberOfPoints="{n}" NumberOfCells="{n}">
      <PointData>
{arrays}      </PointData>
      <Points>
        <DataArray type="Float64" Name="position" NumberOfComponents="3" format="appended" offset="{points_off}"/>
      </Points>
      <Cells>
        <DataArray type="Int64" Name="connectivity" format="appended" offset="{conn_off}"/>
        <DataArray type="Int64" Name="offsets" format="appended" offset="{offs_off}"/>
        <DataArray type="UInt8" Name="types" format="appended" offset="{types_off}"/>
      </Cells>
    </Piece>
  </UnstructuredGrid>
  <AppendedData encoding="base64">
   _"#
    );
    xml.push_str(&blob);
    xml.push_str("\n  </AppendedData>\n</VTKFile>\n");
    super::atomic::write(path, xml.as_bytes())
}

/// Appends `bytes` to `out` in standard base64 (RFC 4648, with padding).
fn base64(bytes: &[u8], out: &mut String) {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    out.reserve(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let word = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            out.push(if k <= chunk.len() {
                ALPHABET[(word >> (18 - 6 * k) & 63) as usize] as char
            } else {
                '='
            });
        }
    }
}

/// The `.pvd` collection of snapshots, `(time, file name relative to the pvd)`.
pub fn write_collection(path: &Path, entries: &[(f64, String)]) -> std::io::Result<()> {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n",
    );
    for (t, file) in entries {
        let _ = writeln!(
            s,
            r#"    <DataSet timestep="{t:e}" part="0" file="{file}"/>"#
        );
    }
    s.push_str("  </Collection>\n</VTKFile>\n");
    super::atomic::write(path, s.as_bytes())
}

#[cfg(test)]
mod tests {
    #[test]
    fn base64_matches_rfc_4648_vectors() {
        for (input, encoded) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            let mut out = String::new();
            super::base64(input.as_bytes(), &mut out);
            assert_eq!(out, encoded);
        }
    }
}
