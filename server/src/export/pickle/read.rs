//! A pickle reader that accepts numpy arrays and plain lists of numbers and nothing else, for
//! label files whose origin nobody vouches for. It runs no code: a global is looked up in a
//! fixed table of the few names numpy's own pickles refer to (protocols 2 to 5, numpy 1.x and
//! 2.x), and each `REDUCE` / `BUILD` is checked against what that name does. Any other global,
//! opcode or shape of data is an error that says what was found.
//!
//! Hostile input is bounded: every read is checked against the input's length before anything
//! is allocated, copies (memo, `DUP`) share their data, containers nest at most a few levels
//! (so no deep recursion and no reference cycles), and decoded numbers are capped.

mod values;

use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;

use values::{Dtype, Global, Kind, Number, Seq, Value, list_array, to_c_order, tuple};

/// Most numbers one pickle may decode to (arrays and lists together): far above any label
/// set (the released ones hold 2000 labels per task), far below what would hurt the server.
const MAX_NUMBERS: usize = 1 << 24;
/// Deepest nesting of tuples and lists: numpy's own state tuples need 3.
const MAX_DEPTH: u8 = 8;

/// Why a pickle was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message} (at byte {pos})")]
pub struct PickleError {
    pub message: String,
    pub pos: usize,
}

/// A numeric array in C order.
#[derive(Debug, Clone, PartialEq)]
pub struct Array {
    pub shape: Vec<usize>,
    pub elements: Elements,
}

/// The elements, widened: integers (and booleans) or floats.
#[derive(Debug, Clone, PartialEq)]
pub enum Elements {
    Int(Vec<i64>),
    Float(Vec<f64>),
}

impl Elements {
    pub fn len(&self) -> usize {
        match self {
            Elements::Int(v) => v.len(),
            Elements::Float(v) => v.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Element `i` as a float.
    pub fn get_f64(&self, i: usize) -> Option<f64> {
        match self {
            Elements::Int(v) => v.get(i).map(|&x| x as f64),
            Elements::Float(v) => v.get(i).copied(),
        }
    }
}

/// Reads the one numpy array, or list (of numbers, or of equally long rows of numbers), that
/// `bytes` pickles.
pub fn read_array(bytes: &[u8]) -> Result<Array, PickleError> {
    let mut m = Machine {
        input: bytes,
        pos: 0,
        stack: Vec::new(),
        marks: Vec::new(),
        memo: HashMap::new(),
        numbers: 0,
    };
    let top = m.run()?;
    let pos = m.pos;
    let err = |message: String| PickleError { message, pos };
    match top {
        Value::Array(a) => Ok(Rc::unwrap_or_clone(a)),
        Value::List(items) => list_array(&items.borrow().items).map_err(err),
        Value::Tuple(items) => list_array(&items.items).map_err(err),
        other => Err(err(format!(
            "the pickle holds {}, not a numpy array or a list of numbers",
            other.describe()
        ))),
    }
}

struct Machine<'a> {
    input: &'a [u8],
    pos: usize,
    stack: Vec<Value>,
    /// Stack lengths at each `MARK`.
    marks: Vec<usize>,
    memo: HashMap<u32, Value>,
    /// Numbers decoded so far, against [`MAX_NUMBERS`].
    numbers: usize,
}

impl Machine<'_> {
    fn fail<T>(&self, message: impl Into<String>) -> Result<T, PickleError> {
        Err(PickleError {
            message: message.into(),
            pos: self.pos,
        })
    }

    fn take(&mut self, n: usize) -> Result<&[u8], PickleError> {
        match self.input.get(self.pos..).filter(|rest| rest.len() >= n) {
            Some(rest) => {
                self.pos += n;
                Ok(&rest[..n])
            }
            None => self.fail(format!(
                "the pickle ends early: {n} more bytes expected, {} left",
                self.input.len().saturating_sub(self.pos)
            )),
        }
    }

    fn byte(&mut self) -> Result<u8, PickleError> {
        Ok(self.take(1)?[0])
    }

    fn u16(&mut self) -> Result<u16, PickleError> {
        let b = self.take(2)?;
        Ok(u16::from_le_bytes([b[0], b[1]]))
    }

    fn u32(&mut self) -> Result<u32, PickleError> {
        let b = self.take(4)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }

    fn u64(&mut self) -> Result<usize, PickleError> {
        let b = self.take(8)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        match usize::try_from(u64::from_le_bytes(a)) {
            Ok(n) => Ok(n),
            Err(_) => self.fail("a length does not fit in memory"),
        }
    }

    fn text(&mut self, n: usize) -> Result<Rc<str>, PickleError> {
        let bytes = self.take(n)?;
        match std::str::from_utf8(bytes) {
            Ok(s) => Ok(Rc::from(s)),
            Err(_) => self.fail("a string is not UTF-8"),
        }
    }

    fn line(&mut self) -> Result<String, PickleError> {
        let rest = self.input.get(self.pos..).unwrap_or_default();
        let Some(end) = rest.iter().position(|&b| b == b'\n') else {
            return self.fail("a global's name has no end of line");
        };
        let s = String::from_utf8_lossy(&rest[..end]).into_owned();
        self.pos += end + 1;
        Ok(s)
    }

    fn push(&mut self, v: Value) {
        self.stack.push(v);
    }

    fn pop(&mut self) -> Result<Value, PickleError> {
        let floor = self.marks.last().copied().unwrap_or(0);
        if self.stack.len() <= floor {
            return self.fail("the pickle's stack runs empty");
        }
        match self.stack.pop() {
            Some(v) => Ok(v),
            None => self.fail("the pickle's stack runs empty"),
        }
    }

    fn pop_mark(&mut self) -> Result<Vec<Value>, PickleError> {
        match self.marks.pop() {
            Some(at) => Ok(self.stack.split_off(at.min(self.stack.len()))),
            None => self.fail("the pickle closes a mark it never opened"),
        }
    }

    fn top(&mut self) -> Result<&mut Value, PickleError> {
        let floor = self.marks.last().copied().unwrap_or(0);
        if self.stack.len() <= floor {
            return self.fail("the pickle's stack runs empty");
        }
        let pos = self.pos;
        self.stack.last_mut().ok_or(PickleError {
            message: "the pickle's stack runs empty".into(),
            pos,
        })
    }

    fn count(&mut self, n: usize) -> Result<(), PickleError> {
        self.numbers = self.numbers.saturating_add(n);
        if self.numbers > MAX_NUMBERS {
            return self.fail(format!("the pickle holds more than {MAX_NUMBERS} numbers"));
        }
        Ok(())
    }

    fn tuple_of(&mut self, items: Vec<Value>) -> Result<(), PickleError> {
        match tuple(items) {
            Ok(t) => {
                self.push(t);
                Ok(())
            }
            Err(e) => self.fail(e),
        }
    }

    fn global(&mut self, module: &str, name: &str) -> Result<(), PickleError> {
        match Global::lookup(module, name) {
            Some(g) => {
                self.push(Value::Global(g));
                Ok(())
            }
            None => self.fail(format!(
                "the pickle refers to `{module}.{name}`: only numpy arrays and lists of numbers \
                 are read, and nothing in a pickle is ever run"
            )),
        }
    }

    /// Appends `items` to the list under them; each must be a number or a row of numbers, so
    /// lists nest at most two levels and never contain themselves.
    fn append(&mut self, items: Vec<Value>) -> Result<(), PickleError> {
        let Value::List(list) = self.top()?.clone() else {
            return self.fail("APPEND onto something that is not a list");
        };
        for item in &items {
            let flat = match item {
                Value::Tuple(s) => s.depth == 1,
                Value::List(s) => !Rc::ptr_eq(s, &list) && s.borrow().depth <= 1,
                Value::Bool(_) | Value::Int(_) | Value::Float(_) => true,
                _ => false,
            };
            if !flat {
                return self.fail(format!(
                    "a list holds {}: only numbers and rows of numbers are read",
                    item.describe()
                ));
            }
        }
        self.count(items.len())?;
        let mut l = list.borrow_mut();
        let depth = items.iter().map(Value::depth).max().unwrap_or(0) + 1;
        l.depth = l.depth.max(depth);
        l.items.extend(items);
        Ok(())
    }

    fn run(&mut self) -> Result<Value, PickleError> {
        loop {
            let op = self.byte()?;
            match op {
                0x80 => {
                    let proto = self.byte()?;
                    if !(2..=5).contains(&proto) {
                        return self.fail(format!("pickle protocol {proto} (2 to 5 are read)"));
                    }
                }
                0x95 => {
                    self.u64()?; // FRAME: only a read-ahead hint
                }
                b'.' => {
                    let top = self.pop()?;
                    return Ok(top);
                }
                b'(' => self.marks.push(self.stack.len()),
                b'0' => {
                    self.pop()?;
                }
                b'1' => {
                    self.pop_mark()?;
                }
                b'2' => {
                    let v = self.top()?.clone();
                    self.push(v);
                }
                b'N' => self.push(Value::None),
                0x88 => self.push(Value::Bool(true)),
                0x89 => self.push(Value::Bool(false)),
                b'K' => {
                    let v = self.byte()?;
                    self.push(Value::Int(i64::from(v)));
                }
                b'M' => {
                    let v = self.u16()?;
                    self.push(Value::Int(i64::from(v)));
                }
                b'J' => {
                    let v = self.u32()? as i32;
                    self.push(Value::Int(i64::from(v)));
                }
                0x8a => {
                    let n = usize::from(self.byte()?);
                    let v = self.long(n)?;
                    self.push(Value::Int(v));
                }
                0x8b => {
                    let n = self.u32()? as usize;
                    let v = self.long(n)?;
                    self.push(Value::Int(v));
                }
                b'G' => {
                    let b = self.take(8)?;
                    let mut a = [0u8; 8];
                    a.copy_from_slice(b);
                    self.push(Value::Float(f64::from_be_bytes(a)));
                }
                b'X' => {
                    let n = self.u32()? as usize;
                    let s = self.text(n)?;
                    self.push(Value::Str(s));
                }
                0x8c => {
                    let n = usize::from(self.byte()?);
                    let s = self.text(n)?;
                    self.push(Value::Str(s));
                }
                0x8d => {
                    let n = self.u64()?;
                    let s = self.text(n)?;
                    self.push(Value::Str(s));
                }
                // Python 2's str (BINSTRING, SHORT_BINSTRING): raw bytes, like numpy's data.
                b'T' => {
                    let n = self.u32()? as usize;
                    let b = Rc::from(self.take(n)?);
                    self.push(Value::Bytes(b));
                }
                b'U' => {
                    let n = usize::from(self.byte()?);
                    let b = Rc::from(self.take(n)?);
                    self.push(Value::Bytes(b));
                }
                b'B' => {
                    let n = self.u32()? as usize;
                    let b = Rc::from(self.take(n)?);
                    self.push(Value::Bytes(b));
                }
                b'C' => {
                    let n = usize::from(self.byte()?);
                    let b = Rc::from(self.take(n)?);
                    self.push(Value::Bytes(b));
                }
                // BINBYTES8, and BYTEARRAY8: how protocol 5 writes an array's buffer in-band.
                0x8e | 0x96 => {
                    let n = self.u64()?;
                    let b = Rc::from(self.take(n)?);
                    self.push(Value::Bytes(b));
                }
                0x97 | 0x98 => {
                    return self.fail(
                        "the pickle's data lies in out-of-band buffers, which a file cannot carry",
                    );
                }
                b')' => self.tuple_of(Vec::new())?,
                0x85 => {
                    let a = self.pop()?;
                    self.tuple_of(vec![a])?;
                }
                0x86 => {
                    let b = self.pop()?;
                    let a = self.pop()?;
                    self.tuple_of(vec![a, b])?;
                }
                0x87 => {
                    let c = self.pop()?;
                    let b = self.pop()?;
                    let a = self.pop()?;
                    self.tuple_of(vec![a, b, c])?;
                }
                b't' => {
                    let items = self.pop_mark()?;
                    self.tuple_of(items)?;
                }
                b']' => self.push(Value::List(Rc::new(RefCell::new(Seq {
                    items: Vec::new(),
                    depth: 1,
                })))),
                b'l' => {
                    let items = self.pop_mark()?;
                    self.push(Value::List(Rc::new(RefCell::new(Seq {
                        items: Vec::new(),
                        depth: 1,
                    }))));
                    self.append(items)?;
                }
                b'a' => {
                    let item = self.pop()?;
                    self.append(vec![item])?;
                }
                b'e' => {
                    let items = self.pop_mark()?;
                    self.append(items)?;
                }
                b'q' => {
                    let id = u32::from(self.byte()?);
                    self.put(id)?;
                }
                b'r' => {
                    let id = self.u32()?;
                    self.put(id)?;
                }
                0x94 => {
                    let id = u32::try_from(self.memo.len()).unwrap_or(u32::MAX);
                    self.put(id)?;
                }
                b'h' => {
                    let id = u32::from(self.byte()?);
                    self.get(id)?;
                }
                b'j' => {
                    let id = self.u32()?;
                    self.get(id)?;
                }
                b'c' => {
                    let module = self.line()?;
                    let name = self.line()?;
                    self.global(&module, &name)?;
                }
                0x93 => {
                    let (Value::Str(name), Value::Str(module)) = (self.pop()?, self.pop()?) else {
                        return self.fail("STACK_GLOBAL needs a module and a name");
                    };
                    self.global(&module, &name)?;
                }
                b'R' => {
                    let args = self.pop()?;
                    let callable = self.pop()?;
                    let v = self.reduce(callable, args)?;
                    self.push(v);
                }
                b'b' => {
                    let state = self.pop()?;
                    let obj = self.pop()?;
                    let v = self.build(obj, state)?;
                    self.push(v);
                }
                other => {
                    self.pos -= 1;
                    return self.fail(format!(
                        "pickle opcode 0x{other:02x} builds something other than a numpy array \
                         or a list of numbers"
                    ));
                }
            }
        }
    }

    fn long(&mut self, n: usize) -> Result<i64, PickleError> {
        if n > 8 {
            return self.fail("an integer does not fit in 64 bits");
        }
        let b = self.take(n)?;
        if n == 0 {
            return Ok(0);
        }
        let mut a = [if b[n - 1] & 0x80 != 0 { 0xff } else { 0 }; 8];
        a[..n].copy_from_slice(b);
        Ok(i64::from_le_bytes(a))
    }

    fn put(&mut self, id: u32) -> Result<(), PickleError> {
        let v = self.top()?.clone();
        self.memo.insert(id, v);
        Ok(())
    }

    fn get(&mut self, id: u32) -> Result<(), PickleError> {
        match self.memo.get(&id) {
            Some(v) => {
                let v = v.clone();
                self.push(v);
                Ok(())
            }
            None => self.fail(format!(
                "the pickle refers to memo entry {id}, never stored"
            )),
        }
    }

    fn reduce(&mut self, callable: Value, args: Value) -> Result<Value, PickleError> {
        let Value::Tuple(args) = args else {
            return self.fail("REDUCE without an argument tuple");
        };
        let args = &args.items;
        let Value::Global(g) = callable else {
            return self.fail(format!("the pickle calls {}", callable.describe()));
        };
        match (g, &args[..]) {
            (Global::Reconstruct, [Value::Global(Global::Ndarray), ..]) => Ok(Value::EmptyArray),
            (Global::Dtype, [Value::Str(code), ..]) => match Dtype::parse(code) {
                Some(d) => Ok(Value::Dtype(d)),
                None => self.fail(format!(
                    "numpy dtype `{code}` is not a number type (bool, int, uint, float)"
                )),
            },
            (Global::FromBuffer, [Value::Bytes(data), Value::Dtype(d), shape, order, ..]) => {
                let fortran = matches!(order, Value::Str(o) if &**o == "F");
                let shape = self.shape(shape)?;
                let a = self.decode(*d, &shape, fortran, data)?;
                Ok(Value::Array(Rc::new(a)))
            }
            (Global::Scalar, [Value::Dtype(d), Value::Bytes(b)]) if b.len() == d.size => {
                self.count(1)?;
                match d.decode(b) {
                    Ok(Number::Int(i)) => Ok(Value::Int(i)),
                    Ok(Number::Float(f)) => Ok(Value::Float(f)),
                    Err(e) => self.fail(e),
                }
            }
            (Global::Encode, [Value::Str(s), Value::Str(enc)])
                if matches!(&**enc, "latin1" | "latin-1" | "iso-8859-1") =>
            {
                let mut out = Vec::with_capacity(s.len());
                for c in s.chars() {
                    match u8::try_from(u32::from(c)) {
                        Ok(b) => out.push(b),
                        Err(_) => return self.fail("latin-1 text with a character above 255"),
                    }
                }
                Ok(Value::Bytes(Rc::from(out)))
            }
            (Global::EmptyBytes, []) => Ok(Value::Bytes(Rc::from(&[][..]))),
            (g, _) => self.fail(format!(
                "the pickle calls {g:?} with arguments numpy never uses"
            )),
        }
    }

    fn build(&mut self, obj: Value, state: Value) -> Result<Value, PickleError> {
        let Value::Tuple(state) = state else {
            return self.fail(format!("BUILD with {} as its state", state.describe()));
        };
        let s = &state.items;
        match obj {
            Value::Dtype(mut d) => {
                // (version, byte order, subarray, names, fields, elsize, alignment, flags)
                if s.get(2..5)
                    .is_some_and(|x| x.iter().any(|v| !matches!(v, Value::None)))
                {
                    return self.fail("structured and sub-array dtypes are not read");
                }
                match s.get(1) {
                    Some(Value::Str(o)) if &**o == ">" => d.little = false,
                    Some(Value::Str(o)) if matches!(&**o, "<" | "|" | "=") => d.little = true,
                    _ => return self.fail("a dtype state without a byte order"),
                }
                Ok(Value::Dtype(d))
            }
            Value::EmptyArray => {
                // (version, shape, dtype, is_fortran, data); numpy before 1.0 left out the version.
                let s = match s.len() {
                    5 => &s[1..],
                    4 => &s[..],
                    _ => return self.fail("an array state of an unknown layout"),
                };
                let (Value::Dtype(d), Value::Bytes(data)) = (&s[1], &s[3]) else {
                    return match &s[3] {
                        Value::List(_) => self.fail("object arrays are not read"),
                        _ => self.fail("an array state without a dtype and its bytes"),
                    };
                };
                let fortran = s[2].int().is_some_and(|f| f != 0);
                let shape = self.shape(&s[0])?;
                let a = self.decode(*d, &shape, fortran, data)?;
                Ok(Value::Array(Rc::new(a)))
            }
            other => self.fail(format!("BUILD on {}", other.describe())),
        }
    }

    fn shape(&self, v: &Value) -> Result<Vec<usize>, PickleError> {
        let Value::Tuple(t) = v else {
            return self.fail("an array shape that is not a tuple");
        };
        t.items
            .iter()
            .map(|d| match d.int().map(usize::try_from) {
                Some(Ok(n)) => Ok(n),
                _ => self.fail("an array shape that is not non-negative integers"),
            })
            .collect()
    }

    fn decode(
        &mut self,
        d: Dtype,
        shape: &[usize],
        fortran: bool,
        data: &[u8],
    ) -> Result<Array, PickleError> {
        let n = shape.iter().try_fold(1usize, |a, &b| a.checked_mul(b));
        let Some(n) = n.filter(|n| n.checked_mul(d.size) == Some(data.len())) else {
            return self.fail(format!(
                "an array of shape {shape:?} and {}-byte elements does not match its {} data bytes",
                d.size,
                data.len()
            ));
        };
        self.count(n)?;
        let mut numbers = Vec::with_capacity(n);
        for chunk in data.chunks_exact(d.size) {
            match d.decode(chunk) {
                Ok(x) => numbers.push(x),
                Err(e) => return self.fail(e),
            }
        }
        if fortran && shape.len() > 1 {
            numbers = to_c_order(&numbers, shape);
        }
        let elements = if d.kind == Kind::Float {
            Elements::Float(
                numbers
                    .iter()
                    .map(|x| match *x {
                        Number::Float(f) => f,
                        Number::Int(i) => i as f64,
                    })
                    .collect(),
            )
        } else {
            Elements::Int(
                numbers
                    .iter()
                    .map(|x| match *x {
                        Number::Int(i) => i,
                        Number::Float(f) => f as i64,
                    })
                    .collect(),
            )
        };
        Ok(Array {
            shape: shape.to_vec(),
            elements,
        })
    }
}

#[cfg(test)]
mod tests;
