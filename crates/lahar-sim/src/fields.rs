//! The particle fields as a named structure-of-arrays registry.
//!
//! Every per-particle quantity is a registered field with a name, a component count and a role.
//! Sorting, removal, output writers and checkpoints enumerate the registry, so a new quantity
//! (temperature, effective viscosity, ...) joins by registering itself and touches none of them.

/// Index of a real-valued field in a [`Fields`] registry.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RealId(pub usize);

/// Index of an integer field in a [`Fields`] registry.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct IntId(pub usize);

/// What a field is for: writers output `State` and `Derived` fields; checkpoints keep `State`
/// and `Internal` fields (everything else is recomputed from them at the next evaluation).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    State,
    Derived,
    /// Solver bookkeeping that a restart needs but users do not.
    Internal,
    Scratch,
}

impl Role {
    pub fn written(self) -> bool {
        matches!(self, Role::State | Role::Derived)
    }

    pub fn checkpointed(self) -> bool {
        matches!(self, Role::State | Role::Internal)
    }
}

#[derive(Clone, Debug)]
pub struct RealField {
    pub name: &'static str,
    pub comps: usize,
    pub role: Role,
    pub data: Vec<f64>,
}

#[derive(Clone, Debug)]
pub struct IntField {
    pub name: &'static str,
    pub role: Role,
    pub data: Vec<u32>,
}

#[derive(Clone, Debug, Default)]
pub struct Fields {
    len: usize,
    pub real: Vec<RealField>,
    pub int: Vec<IntField>,
}

impl Fields {
    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    pub fn add_real(&mut self, name: &'static str, comps: usize, role: Role) -> RealId {
        assert!(
            self.real.iter().all(|f| f.name != name),
            "field {name} registered twice"
        );
        self.real.push(RealField {
            name,
            comps,
            role,
            data: vec![0.0; self.len * comps],
        });
        RealId(self.real.len() - 1)
    }

    pub fn add_int(&mut self, name: &'static str, role: Role) -> IntId {
        assert!(
            self.int.iter().all(|f| f.name != name),
            "field {name} registered twice"
        );
        self.int.push(IntField {
            name,
            role,
            data: vec![0; self.len],
        });
        IntId(self.int.len() - 1)
    }

    /// Grows every field to `len` particles, new entries zero.
    pub fn resize(&mut self, len: usize) {
        self.len = len;
        for f in &mut self.real {
            f.data.resize(len * f.comps, 0.0);
        }
        for f in &mut self.int {
            f.data.resize(len, 0);
        }
    }

    /// The real field registered as `name`.
    pub fn real_named(&self, name: &str) -> Option<RealId> {
        self.real.iter().position(|f| f.name == name).map(RealId)
    }

    pub fn scalar(&self, id: RealId) -> &[f64] {
        &self.real[id.0].data
    }

    pub fn scalar_mut(&mut self, id: RealId) -> &mut [f64] {
        &mut self.real[id.0].data
    }

    pub fn vector<const D: usize>(&self, id: RealId) -> &[[f64; D]] {
        debug_assert_eq!(self.real[id.0].comps, D);
        self.real[id.0].data.as_chunks::<D>().0
    }

    pub fn vector_mut<const D: usize>(&mut self, id: RealId) -> &mut [[f64; D]] {
        debug_assert_eq!(self.real[id.0].comps, D);
        self.real[id.0].data.as_chunks_mut::<D>().0
    }

    pub fn ints(&self, id: IntId) -> &[u32] {
        &self.int[id.0].data
    }

    pub fn ints_mut(&mut self, id: IntId) -> &mut [u32] {
        &mut self.int[id.0].data
    }

    /// Moves a field's storage out, so that a pass can write it while reading the others;
    /// [`Fields::restore`] puts it back.
    pub fn take(&mut self, id: RealId) -> Vec<f64> {
        std::mem::take(&mut self.real[id.0].data)
    }

    pub fn restore(&mut self, id: RealId, data: Vec<f64>) {
        debug_assert_eq!(data.len(), self.len * self.real[id.0].comps);
        self.real[id.0].data = data;
    }

    /// Reorders (and drops) particles: new particle `i` is old particle `order[i]`.
    pub fn gather(&mut self, order: &[u32]) {
        for f in &mut self.real {
            let c = f.comps;
            let mut out = Vec::with_capacity(order.len() * c);
            for &i in order {
                let i = i as usize;
                out.extend_from_slice(&f.data[i * c..(i + 1) * c]);
            }
            f.data = out;
        }
        for f in &mut self.int {
            f.data = order.iter().map(|&i| f.data[i as usize]).collect();
        }
        self.len = order.len();
    }
}
