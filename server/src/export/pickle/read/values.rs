//! The values the restricted reader builds: numpy dtypes, the few numpy globals it knows, and
//! the stack's values (shared where pickle shares them, with their nesting depth kept).

use std::cell::RefCell;
use std::rc::Rc;

use super::{Array, Elements, MAX_DEPTH};

/// An element type numpy pickles name by a code such as `i8` or `f4`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Dtype {
    pub(super) kind: Kind,
    pub(super) size: usize,
    pub(super) little: bool,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Kind {
    Bool,
    Int,
    UInt,
    Float,
}

impl Dtype {
    pub(super) fn parse(code: &str) -> Option<Dtype> {
        let (little, rest) = match code.as_bytes().first()? {
            b'<' | b'=' | b'|' => (true, &code[1..]),
            b'>' => (false, &code[1..]),
            _ => (true, code),
        };
        if rest == "?" {
            return Some(Dtype {
                kind: Kind::Bool,
                size: 1,
                little,
            });
        }
        let kind = match rest.as_bytes().first()? {
            b'b' => Kind::Bool,
            b'i' => Kind::Int,
            b'u' => Kind::UInt,
            b'f' => Kind::Float,
            _ => return None,
        };
        let size: usize = rest[1..].parse().ok()?;
        let ok = match kind {
            Kind::Bool => size == 1,
            Kind::Int | Kind::UInt => matches!(size, 1 | 2 | 4 | 8),
            Kind::Float => matches!(size, 4 | 8),
        };
        ok.then_some(Dtype { kind, size, little })
    }

    /// Element `bytes` (exactly `size` of them) as a number.
    pub(super) fn decode(&self, bytes: &[u8]) -> Result<Number, String> {
        let mut b = [0u8; 8];
        if self.little {
            b[..self.size].copy_from_slice(bytes);
        } else {
            for (i, &x) in bytes.iter().rev().enumerate() {
                b[i] = x;
            }
        }
        let raw = u64::from_le_bytes(b);
        Ok(match (self.kind, self.size) {
            (Kind::Float, 4) => Number::Float(f64::from(f32::from_bits(raw as u32))),
            (Kind::Float, _) => Number::Float(f64::from_bits(raw)),
            (Kind::Bool, _) => Number::Int(i64::from(raw != 0)),
            (Kind::UInt, _) => Number::Int(
                i64::try_from(raw).map_err(|_| format!("uint64 value {raw} is too large"))?,
            ),
            (Kind::Int, size) => {
                // Sign-extend from `size` bytes.
                let shift = 64 - 8 * size as u32;
                Number::Int(((raw << shift) as i64) >> shift)
            }
        })
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Number {
    Int(i64),
    Float(f64),
}

/// The names numpy's pickles refer to, and the one string helper protocol 2 needs for bytes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Global {
    /// `numpy.core.multiarray._reconstruct`: an empty array its `BUILD` fills.
    Reconstruct,
    /// `numpy.ndarray`, the class `_reconstruct` is given.
    Ndarray,
    /// `numpy.dtype`.
    Dtype,
    /// `numpy.core.numeric._frombuffer`: protocol 5's whole array in one call.
    FromBuffer,
    /// `numpy.core.multiarray.scalar`: a numpy scalar such as `np.int64(1)`.
    Scalar,
    /// `_codecs.encode(text, 'latin1')`: how protocol 2 writes bytes from Python 3.
    Encode,
    /// `bytes()`: how protocol 2 writes empty bytes (an empty array's data).
    EmptyBytes,
}

impl Global {
    pub(super) fn lookup(module: &str, name: &str) -> Option<Global> {
        let numpy_core = |sub: &str| {
            module == format!("numpy.core.{sub}") || module == format!("numpy._core.{sub}")
        };
        Some(match name {
            "_reconstruct" if numpy_core("multiarray") => Global::Reconstruct,
            "scalar" if numpy_core("multiarray") => Global::Scalar,
            "_frombuffer" if numpy_core("numeric") => Global::FromBuffer,
            "ndarray" if module == "numpy" => Global::Ndarray,
            "dtype" if module == "numpy" => Global::Dtype,
            "encode" if module == "_codecs" => Global::Encode,
            "bytes" if matches!(module, "builtins" | "__builtin__") => Global::EmptyBytes,
            _ => return None,
        })
    }
}

/// A tuple or list's items and how deep they nest.
#[derive(Debug, Default)]
pub(super) struct Seq {
    pub(super) items: Vec<Value>,
    pub(super) depth: u8,
}

#[derive(Debug, Clone)]
pub(super) enum Value {
    None,
    Bool(bool),
    Int(i64),
    Float(f64),
    Str(Rc<str>),
    Bytes(Rc<[u8]>),
    Tuple(Rc<Seq>),
    /// Shared, because the memo and `APPENDS` act on the same list.
    List(Rc<RefCell<Seq>>),
    Global(Global),
    /// `_reconstruct(ndarray, ...)`, waiting for its `BUILD`.
    EmptyArray,
    /// `dtype(code, ...)`, waiting for (or past) its `BUILD`, which sets the byte order.
    Dtype(Dtype),
    Array(Rc<Array>),
}

impl Value {
    pub(super) fn describe(&self) -> &'static str {
        match self {
            Value::None => "None",
            Value::Bool(_) => "a bool",
            Value::Int(_) => "an int",
            Value::Float(_) => "a float",
            Value::Str(_) => "a string",
            Value::Bytes(_) => "bytes",
            Value::Tuple(_) => "a tuple",
            Value::List(_) => "a list",
            Value::Global(_) => "a numpy name",
            Value::EmptyArray => "an unfinished array",
            Value::Dtype(_) => "a dtype",
            Value::Array(_) => "a numpy array",
        }
    }

    pub(super) fn depth(&self) -> u8 {
        match self {
            Value::Tuple(s) => s.depth,
            Value::List(s) => s.borrow().depth,
            _ => 0,
        }
    }

    pub(super) fn number(&self) -> Option<Number> {
        match *self {
            Value::Bool(b) => Some(Number::Int(i64::from(b))),
            Value::Int(i) => Some(Number::Int(i)),
            Value::Float(f) => Some(Number::Float(f)),
            _ => None,
        }
    }

    pub(super) fn int(&self) -> Option<i64> {
        match *self {
            Value::Bool(b) => Some(i64::from(b)),
            Value::Int(i) => Some(i),
            _ => None,
        }
    }
}

pub(super) fn tuple(items: Vec<Value>) -> Result<Value, String> {
    let depth = 1 + items.iter().map(Value::depth).max().unwrap_or(0);
    if depth > MAX_DEPTH {
        return Err(format!(
            "tuples and lists nest deeper than {MAX_DEPTH} levels"
        ));
    }
    Ok(Value::Tuple(Rc::new(Seq { items, depth })))
}

/// A list's or tuple's items as an array: numbers, or rows of numbers of one length.
pub(super) fn list_array(items: &[Value]) -> Result<Array, String> {
    let mut numbers = Vec::with_capacity(items.len());
    let mut width = None;
    for (i, item) in items.iter().enumerate() {
        let row: Vec<Number> = match item {
            Value::Tuple(s) => row(&s.items, i)?,
            Value::List(s) => row(&s.borrow().items, i)?,
            v => vec![
                v.number()
                    .ok_or_else(|| format!("item {i} is {}, not a number", v.describe()))?,
            ],
        };
        let w = if matches!(item, Value::Tuple(_) | Value::List(_)) {
            Some(row.len())
        } else {
            None
        };
        if i > 0 && w != width {
            return Err(format!(
                "item {i} is not shaped like item 0 (rows must all be lists of one length)"
            ));
        }
        width = w;
        numbers.extend(row);
    }
    let mut shape = vec![items.len()];
    shape.extend(width);
    let elements = if numbers.iter().all(|n| matches!(n, Number::Int(_))) {
        Elements::Int(
            numbers
                .iter()
                .filter_map(|n| match n {
                    Number::Int(i) => Some(*i),
                    Number::Float(_) => None,
                })
                .collect(),
        )
    } else {
        Elements::Float(
            numbers
                .iter()
                .map(|n| match *n {
                    Number::Int(i) => i as f64,
                    Number::Float(f) => f,
                })
                .collect(),
        )
    };
    Ok(Array { shape, elements })
}

fn row(items: &[Value], i: usize) -> Result<Vec<Number>, String> {
    items
        .iter()
        .enumerate()
        .map(|(j, v)| {
            v.number()
                .ok_or_else(|| format!("item {i}, {j} is {}, not a number", v.describe()))
        })
        .collect()
}

/// Column-major `data` of `shape` in row-major order.
pub(super) fn to_c_order<T: Copy>(data: &[T], shape: &[usize]) -> Vec<T> {
    let mut out = Vec::with_capacity(data.len());
    let mut index = vec![0usize; shape.len()];
    for _ in 0..data.len() {
        let mut f = 0;
        let mut stride = 1;
        for (k, &i) in index.iter().enumerate() {
            f += i * stride;
            stride *= shape[k];
        }
        out.push(data[f]);
        // Next C-order index: the last axis runs fastest.
        for k in (0..shape.len()).rev() {
            index[k] += 1;
            if index[k] < shape[k] {
                break;
            }
            index[k] = 0;
        }
    }
    out
}
