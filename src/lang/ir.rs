//! The typed intermediate representation: what the checker produces and
//! the closure compiler consumes. Every expression carries its type;
//! variables are resolved to per-function local slots; integer-to-float
//! coercions are explicit; schema calls have every argument filled in.

use std::fmt::{self, Write};

use super::builtins::{self, Builtin};
use super::source::Span;
use super::types::Ty;

/// A local variable of one function instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct LocalId(pub u32);

/// What the IR knows about a local.
#[derive(Clone, Debug, PartialEq)]
pub struct Local {
    /// Name as written.
    pub name: String,
    /// Type.
    pub ty: Ty,
    /// Whether it may be assigned after declaration.
    pub mutable: bool,
}

/// Binary operators on numbers and vectors.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BinOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `%`
    Rem,
    /// `**`
    Pow,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `==`
    Eq,
    /// `!=`
    Ne,
}

impl BinOp {
    /// The operator as written.
    pub fn symbol(self) -> &'static str {
        match self {
            BinOp::Add => "+",
            BinOp::Sub => "-",
            BinOp::Mul => "*",
            BinOp::Div => "/",
            BinOp::Rem => "%",
            BinOp::Pow => "**",
            BinOp::Lt => "<",
            BinOp::Le => "<=",
            BinOp::Gt => ">",
            BinOp::Ge => ">=",
            BinOp::Eq => "==",
            BinOp::Ne => "!=",
        }
    }

    /// Parse an operator name from rhai's AST.
    pub fn from_symbol(s: &str) -> Option<BinOp> {
        Some(match s {
            "+" => BinOp::Add,
            "-" => BinOp::Sub,
            "*" => BinOp::Mul,
            "/" => BinOp::Div,
            "%" => BinOp::Rem,
            "**" => BinOp::Pow,
            "<" => BinOp::Lt,
            "<=" => BinOp::Le,
            ">" => BinOp::Gt,
            ">=" => BinOp::Ge,
            "==" => BinOp::Eq,
            "!=" => BinOp::Ne,
            _ => return None,
        })
    }

    /// Whether it compares and yields a bool.
    pub fn is_comparison(self) -> bool {
        matches!(
            self,
            BinOp::Lt | BinOp::Le | BinOp::Gt | BinOp::Ge | BinOp::Eq | BinOp::Ne
        )
    }
}

/// A typed expression.
#[derive(Clone, Debug, PartialEq)]
pub struct TExpr {
    /// What it computes.
    pub kind: Expr,
    /// Its type.
    pub ty: Ty,
    /// Where it was written.
    pub span: Span,
}

/// Expression forms.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// Float literal.
    Float(f64),
    /// Integer literal.
    Int(i64),
    /// Boolean literal.
    Bool(bool),
    /// An entity name: set index and name index.
    Name {
        /// Index of the entity set in the schema.
        set: u16,
        /// Index of the name in the set.
        index: u16,
        /// The name.
        name: String,
    },
    /// `()`.
    Unit,
    /// `[a, b, c]`; elements are floats.
    VecLit(Vec<TExpr>),
    /// A local's value.
    Local(LocalId),
    /// Integer to float.
    ToFloat(Box<TExpr>),
    /// Unary minus.
    Neg(Box<TExpr>),
    /// Logical not.
    Not(Box<TExpr>),
    /// Arithmetic or comparison.
    Binary(BinOp, Box<TExpr>, Box<TExpr>),
    /// `&&`, short-circuit.
    And(Box<TExpr>, Box<TExpr>),
    /// `||`, short-circuit.
    Or(Box<TExpr>, Box<TExpr>),
    /// `v[i]` of a vector.
    Index(Box<TExpr>, Box<TExpr>),
    /// `.x` (`len` 1, a float) or `.xyz` (`len` 3, a vec3).
    Swizzle {
        /// The vector.
        base: Box<TExpr>,
        /// First component.
        start: u16,
        /// Number of components.
        len: u16,
    },
    /// A builtin call.
    Builtin(Builtin, Vec<TExpr>),
    /// A schema function (host primitive, setter, reset, plan) by index in
    /// the schema, with every argument present (defaults filled in).
    Schema(usize, Vec<TExpr>),
    /// A call to a function instance of this program.
    Call(usize, Vec<TExpr>),
    /// `if` yielding a value.
    If(Box<TExpr>, Box<Block>, Box<Block>),
    /// `{ ... }` yielding a value.
    Block(Box<Block>),
}

/// An assignable place.
#[derive(Clone, Debug, PartialEq)]
pub enum Place {
    /// The whole local.
    Local(LocalId),
    /// One component, dynamic index.
    Index(LocalId, TExpr),
    /// Components `start .. start + len`.
    Swizzle(LocalId, u16, u16),
}

impl Place {
    /// The local the place belongs to.
    pub fn local(&self) -> LocalId {
        match self {
            Place::Local(l) | Place::Index(l, _) | Place::Swizzle(l, ..) => *l,
        }
    }
}

/// A statement.
#[derive(Clone, Debug, PartialEq)]
pub enum Stmt {
    /// `let` / `const`.
    Let(LocalId, TExpr),
    /// `place = value` or `place op= value` (the value already coerced).
    Assign(Place, Option<BinOp>, TExpr),
    /// An expression evaluated for its effect.
    Expr(TExpr),
    /// `for var in start..end` or `start..=end` (both constant).
    For {
        /// Loop variable (int).
        var: LocalId,
        /// First value.
        start: i64,
        /// The last value when `inclusive`, else one past it. Kept as
        /// written: `i64::MAX..=i64::MAX` runs once, and `end + 1` would
        /// overflow.
        end: i64,
        /// `..=` rather than `..`.
        inclusive: bool,
        /// Body.
        body: Block,
    },
    /// `break`.
    Break,
    /// `continue`.
    Continue,
    /// `return value` (coerced to the function's return type).
    Return(TExpr),
}

/// A block: statements, then the value it yields (if any).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Block {
    /// Statements in order.
    pub stmts: Vec<Stmt>,
    /// The block's value; `None` yields `()`.
    pub tail: Option<TExpr>,
}

/// One instance of a function, checked for one list of argument types.
#[derive(Clone, Debug, PartialEq)]
pub struct Function {
    /// Name as written (`main` for a reward program's top level).
    pub name: String,
    /// Parameters, in order.
    pub params: Vec<LocalId>,
    /// Every local, indexed by `LocalId`.
    pub locals: Vec<Local>,
    /// Body.
    pub body: Block,
    /// Return type.
    pub ret: Ty,
}

/// A checked program.
#[derive(Clone, Debug, PartialEq)]
pub struct Program {
    /// Function instances; `entry` is the one the host calls.
    pub functions: Vec<Function>,
    /// Index of the entry instance.
    pub entry: usize,
    /// For each entry parameter, the index of the schema input it binds.
    pub inputs: Vec<usize>,
    /// Static upper bound on operations in one call of the entry.
    pub op_bound: u64,
    /// Names of the schema's functions, by the index `Expr::Schema` uses
    /// (kept so the IR prints readably without the schema).
    pub schema_functions: Vec<String>,
}

impl fmt::Display for Program {
    /// Rhai-like text with every type written out, for snapshots and
    /// `lingo check --ir`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut out = String::new();
        writeln!(
            out,
            "// entry: {} · operation bound: {}",
            self.functions[self.entry].name, self.op_bound
        )?;
        for func in &self.functions {
            let p = Printer {
                func,
                program: self,
            };
            let params: Vec<String> = func
                .params
                .iter()
                .map(|l| format!("{}: {}", p.name(*l), func.locals[l.0 as usize].ty))
                .collect();
            writeln!(
                out,
                "fn {}({}) -> {} {{",
                func.name,
                params.join(", "),
                func.ret
            )?;
            p.block_body(&mut out, &func.body, 1)?;
            writeln!(out, "}}")?;
        }
        f.write_str(&out)
    }
}

struct Printer<'a> {
    func: &'a Function,
    program: &'a Program,
}

impl Printer<'_> {
    fn name(&self, l: LocalId) -> String {
        let local = &self.func.locals[l.0 as usize];
        format!("{}#{}", local.name, l.0)
    }

    fn block_body(&self, out: &mut String, b: &Block, depth: usize) -> fmt::Result {
        let pad = "    ".repeat(depth);
        for s in &b.stmts {
            out.push_str(&pad);
            self.stmt(out, s, depth)?;
            out.push('\n');
        }
        if let Some(t) = &b.tail {
            out.push_str(&pad);
            self.expr(out, t, depth)?;
            out.push('\n');
        }
        Ok(())
    }

    fn block(&self, out: &mut String, b: &Block, depth: usize) -> fmt::Result {
        out.push_str("{\n");
        self.block_body(out, b, depth + 1)?;
        out.push_str(&"    ".repeat(depth));
        out.push('}');
        Ok(())
    }

    fn stmt(&self, out: &mut String, s: &Stmt, depth: usize) -> fmt::Result {
        match s {
            Stmt::Let(l, e) => {
                let local = &self.func.locals[l.0 as usize];
                let kw = if local.mutable { "let" } else { "const" };
                write!(out, "{kw} {}: {} = ", self.name(*l), local.ty)?;
                self.expr(out, e, depth)?;
                out.push(';');
            }
            Stmt::Assign(place, op, e) => {
                match place {
                    Place::Local(l) => out.push_str(&self.name(*l)),
                    Place::Index(l, i) => {
                        write!(out, "{}[", self.name(*l))?;
                        self.expr(out, i, depth)?;
                        out.push(']');
                    }
                    Place::Swizzle(l, start, len) => {
                        write!(out, "{}.{}", self.name(*l), swizzle_name(*start, *len))?
                    }
                }
                write!(out, " {}= ", op.map_or("", |o| o.symbol()))?;
                self.expr(out, e, depth)?;
                out.push(';');
            }
            Stmt::Expr(e) => {
                self.expr(out, e, depth)?;
                out.push(';');
            }
            Stmt::For {
                var,
                start,
                end,
                inclusive,
                body,
            } => {
                let dots = if *inclusive { "..=" } else { ".." };
                write!(out, "for {} in {start}{dots}{end} ", self.name(*var))?;
                self.block(out, body, depth)?;
            }
            Stmt::Break => out.push_str("break;"),
            Stmt::Continue => out.push_str("continue;"),
            Stmt::Return(e) => {
                out.push_str("return ");
                self.expr(out, e, depth)?;
                out.push(';');
            }
        }
        Ok(())
    }

    fn expr(&self, out: &mut String, e: &TExpr, depth: usize) -> fmt::Result {
        match &e.kind {
            Expr::Float(x) => write!(out, "{x:?}")?,
            Expr::Int(i) => write!(out, "{i}")?,
            Expr::Bool(b) => write!(out, "{b}")?,
            Expr::Name { name, .. } => write!(out, "{name:?}")?,
            Expr::Unit => out.push_str("()"),
            Expr::VecLit(items) => {
                out.push('[');
                self.list(out, items, depth)?;
                out.push(']');
            }
            Expr::Local(l) => out.push_str(&self.name(*l)),
            Expr::ToFloat(x) => {
                out.push_str("float(");
                self.expr(out, x, depth)?;
                out.push(')');
            }
            Expr::Neg(x) => {
                out.push_str("-(");
                self.expr(out, x, depth)?;
                out.push(')');
            }
            Expr::Not(x) => {
                out.push_str("!(");
                self.expr(out, x, depth)?;
                out.push(')');
            }
            Expr::Binary(op, a, b) => {
                out.push('(');
                self.expr(out, a, depth)?;
                write!(out, " {} ", op.symbol())?;
                self.expr(out, b, depth)?;
                write!(out, "):{}", e.ty)?;
            }
            Expr::And(a, b) | Expr::Or(a, b) => {
                let op = if matches!(e.kind, Expr::And(..)) {
                    "&&"
                } else {
                    "||"
                };
                out.push('(');
                self.expr(out, a, depth)?;
                write!(out, " {op} ")?;
                self.expr(out, b, depth)?;
                out.push(')');
            }
            Expr::Index(v, i) => {
                self.expr(out, v, depth)?;
                out.push('[');
                self.expr(out, i, depth)?;
                out.push(']');
            }
            Expr::Swizzle { base, start, len } => {
                self.expr(out, base, depth)?;
                write!(out, ".{}", swizzle_name(*start, *len))?;
            }
            Expr::Builtin(b, args) => {
                write!(out, "{}(", builtins::name(*b))?;
                self.list(out, args, depth)?;
                write!(out, "):{}", e.ty)?;
            }
            Expr::Schema(i, args) => {
                let name = self
                    .program
                    .schema_functions
                    .get(*i)
                    .map_or("?", String::as_str);
                write!(out, "{name}(")?;
                self.list(out, args, depth)?;
                out.push(')');
            }
            Expr::Call(i, args) => {
                // Instances of one helper share its name; `#i` tells them apart.
                let name = self
                    .program
                    .functions
                    .get(*i)
                    .map_or("?", |f| f.name.as_str());
                write!(out, "{name}#{i}(")?;
                self.list(out, args, depth)?;
                write!(out, "):{}", e.ty)?;
            }
            Expr::If(c, t, f) => {
                out.push_str("if ");
                self.expr(out, c, depth)?;
                out.push(' ');
                self.block(out, t, depth)?;
                if !f.stmts.is_empty() || f.tail.is_some() {
                    out.push_str(" else ");
                    self.block(out, f, depth)?;
                }
            }
            Expr::Block(b) => self.block(out, b, depth)?,
        }
        Ok(())
    }

    fn list(&self, out: &mut String, items: &[TExpr], depth: usize) -> fmt::Result {
        for (i, item) in items.iter().enumerate() {
            if i > 0 {
                out.push_str(", ");
            }
            self.expr(out, item, depth)?;
        }
        Ok(())
    }
}

/// `x`, `y`, `z`, `w` or `xyz` for a component range.
pub fn swizzle_name(start: u16, len: u16) -> &'static str {
    match (start, len) {
        (0, 1) => "x",
        (1, 1) => "y",
        (2, 1) => "z",
        (3, 1) => "w",
        (0, 3) => "xyz",
        _ => "?",
    }
}

/// The component range of a property name.
pub fn swizzle(name: &str) -> Option<(u16, u16)> {
    Some(match name {
        "x" => (0, 1),
        "y" => (1, 1),
        "z" => (2, 1),
        "w" => (3, 1),
        "xyz" => (0, 3),
        _ => return None,
    })
}

/// How many times `for _ in start..end` (or `..=`) runs, as Rhai counts.
///
/// ```
/// use lingo::lang::ir::trip_count;
/// assert_eq!(trip_count(0, 3, false), 3);
/// assert_eq!(trip_count(i64::MAX, i64::MAX, true), 1);
/// assert_eq!(trip_count(i64::MIN, i64::MAX, true), u64::MAX); // saturates
/// assert_eq!(trip_count(5, 3, false), 0);
/// ```
pub fn trip_count(start: i64, end: i64, inclusive: bool) -> u64 {
    let n = i128::from(end) - i128::from(start) + i128::from(inclusive);
    u64::try_from(n.max(0)).unwrap_or(u64::MAX)
}

/// Call `f` on every expression in a block, depth first.
pub fn visit_exprs<'e>(b: &'e Block, f: &mut dyn FnMut(&'e TExpr)) {
    for s in &b.stmts {
        match s {
            Stmt::Let(_, e) | Stmt::Expr(e) | Stmt::Return(e) => visit_expr(e, f),
            Stmt::Assign(place, _, e) => {
                if let Place::Index(_, i) = place {
                    visit_expr(i, f);
                }
                visit_expr(e, f);
            }
            Stmt::For { body, .. } => visit_exprs(body, f),
            Stmt::Break | Stmt::Continue => {}
        }
    }
    if let Some(t) = &b.tail {
        visit_expr(t, f);
    }
}

/// Call `f` on `e` and every expression inside it, depth first.
pub fn visit_expr<'e>(e: &'e TExpr, f: &mut dyn FnMut(&'e TExpr)) {
    visit(e, f, true);
}

/// Call `f` on `e` and the expressions inside it, but not inside the
/// blocks of its `if`s and block expressions (an `if`'s condition is
/// visited).
pub fn visit_expr_shallow<'e>(e: &'e TExpr, f: &mut dyn FnMut(&'e TExpr)) {
    visit(e, f, false);
}

fn visit<'e>(e: &'e TExpr, f: &mut dyn FnMut(&'e TExpr), into_blocks: bool) {
    f(e);
    match &e.kind {
        Expr::VecLit(items)
        | Expr::Builtin(_, items)
        | Expr::Schema(_, items)
        | Expr::Call(_, items) => items.iter().for_each(|x| visit(x, f, into_blocks)),
        Expr::ToFloat(x) | Expr::Neg(x) | Expr::Not(x) | Expr::Swizzle { base: x, .. } => {
            visit(x, f, into_blocks)
        }
        Expr::Binary(_, a, b) | Expr::And(a, b) | Expr::Or(a, b) | Expr::Index(a, b) => {
            visit(a, f, into_blocks);
            visit(b, f, into_blocks);
        }
        Expr::If(c, t, e2) => {
            visit(c, f, into_blocks);
            if into_blocks {
                visit_exprs(t, f);
                visit_exprs(e2, f);
            }
        }
        Expr::Block(b) if into_blocks => visit_exprs(b, f),
        _ => {}
    }
}
