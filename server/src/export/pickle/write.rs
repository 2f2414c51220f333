//! Pickles 1-D numpy arrays (int64 / int32) the way `pickle.dump(np.array(...))` does, so the
//! files load with plain `pickle.load` in the loaders researchers already have. The opcode
//! sequence below is what numpy's `ndarray.__reduce__` produces (protocol 3), referring to
//! `numpy.core.multiarray._reconstruct`, which numpy 1.x and 2.x load.

/// Element types we write.
#[derive(Clone, Copy, Debug)]
pub enum Dtype {
    I64,
    I32,
}

impl Dtype {
    fn code(self) -> &'static str {
        match self {
            Dtype::I64 => "i8",
            Dtype::I32 => "i4",
        }
    }
}

fn global(out: &mut Vec<u8>, module: &str, name: &str) {
    out.push(b'c');
    out.extend_from_slice(module.as_bytes());
    out.push(b'\n');
    out.extend_from_slice(name.as_bytes());
    out.push(b'\n');
}

fn int(out: &mut Vec<u8>, v: i32) {
    if (0..256).contains(&v) {
        out.push(b'K');
        out.push(v as u8);
    } else {
        out.push(b'J');
        out.extend_from_slice(&v.to_le_bytes());
    }
}

fn unicode(out: &mut Vec<u8>, s: &str) {
    out.push(b'X');
    out.extend_from_slice(&(s.len() as u32).to_le_bytes());
    out.extend_from_slice(s.as_bytes());
}

/// A pickled numpy array of shape `(len,)` whose little-endian element bytes are `data`.
fn array(dtype: Dtype, len: usize, data: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(data.len() + 128);
    out.extend_from_slice(b"\x80\x03");
    global(&mut out, "numpy.core.multiarray", "_reconstruct");
    global(&mut out, "numpy", "ndarray");
    int(&mut out, 0);
    out.push(0x85); // TUPLE1
    out.extend_from_slice(b"C\x01b"); // SHORT_BINBYTES b'b'
    out.push(0x87); // TUPLE3
    out.push(b'R'); // REDUCE
    out.push(b'('); // MARK: the state tuple
    int(&mut out, 1);
    int(&mut out, i32::try_from(len).unwrap_or(i32::MAX));
    out.push(0x85);
    global(&mut out, "numpy", "dtype");
    unicode(&mut out, dtype.code());
    out.push(0x89); // False
    out.push(0x88); // True
    out.push(0x87);
    out.push(b'R');
    out.push(b'(');
    int(&mut out, 3);
    unicode(&mut out, "<");
    out.extend_from_slice(b"NNN");
    int(&mut out, -1);
    int(&mut out, -1);
    int(&mut out, 0);
    out.push(b't');
    out.push(b'b'); // BUILD dtype
    out.push(0x89); // not Fortran order
    out.push(b'B'); // BINBYTES
    out.extend_from_slice(&(data.len() as u32).to_le_bytes());
    out.extend_from_slice(data);
    out.push(b't');
    out.push(b'b'); // BUILD array
    out.push(b'.');
    out
}

pub fn i64_array(values: &[i64]) -> Vec<u8> {
    let data: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
    array(Dtype::I64, values.len(), &data)
}

pub fn i32_array(values: &[i32]) -> Vec<u8> {
    let data: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
    array(Dtype::I32, values.len(), &data)
}
