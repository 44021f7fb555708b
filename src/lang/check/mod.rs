//! The type checker: rhai's AST in, typed IR and diagnostics out.
//!
//! Helper functions have untyped parameters in Rhai; the checker types
//! them by instantiating each helper once per list of argument types at its
//! call sites (no recursion exists, so this always ends). The entry's
//! parameters are typed by the schema. Every diagnostic carries a span and,
//! where the repair is mechanical, a fix.

mod api_calls;
mod call;
mod expr;
mod int_vectors;
mod stmt;

use std::collections::{BTreeMap, HashMap, HashSet};

use rhai::{ASTNode, Position, AST};

use super::builtins;
use super::diagnostic::{Code, Diagnostic};
use super::ir::{Block, Function, Local, LocalId, Program, Stmt, TExpr};
use super::schema::{FunctionKind, ProgramKind, Schema};
use super::source::{SourceText, Span};
use super::types::Ty;

/// Most argument-type lists one helper is checked for. Real programs call
/// a helper with one or two (a float or an int literal).
const MAX_INSTANCES_PER_HELPER: usize = 8;

/// Most helper instances in one program: bounds checking work to a small
/// multiple of the source's size.
const MAX_INSTANCES: usize = 128;

/// A script function as rhai parsed it.
struct FnDef<'a> {
    params: Vec<String>,
    body: Vec<&'a rhai::Stmt>,
    /// Span of the name in `fn name(`.
    name_span: Span,
    /// Byte offset of the `)` closing the parameter list.
    params_close: Option<usize>,
}

/// Per-instance state while checking one function body.
struct FnCx {
    name: String,
    locals: Vec<Local>,
    scopes: Vec<Vec<(String, LocalId)>>,
    /// Each visible name's locals, innermost last: lookups were a walk of
    /// every scope, quadratic in a program of thousands of locals.
    visible: HashMap<String, Vec<LocalId>>,
    /// Values of `const` integers, for `zeros(N)` and `0..N`.
    consts: HashMap<LocalId, i64>,
    /// Span of an integer literal initialising a local, to fix `let x = 0`.
    int_inits: HashMap<LocalId, Span>,
    /// Locals declared with no value (`let x = ();`, Python's `let x =
    /// None;`): the span of that initialiser and whether it was `None`.
    /// The first assignment gives the local its type; the initialiser is
    /// then fixed to that type's zero.
    unset: HashMap<LocalId, (Span, bool)>,
    /// Types and spans of every `return`.
    returns: Vec<(Ty, Span)>,
    loop_depth: usize,
    /// For the entry controller: where to add a missing parameter.
    params_close: Option<usize>,
    is_entry: bool,
}

impl FnCx {
    fn new(name: &str, params_close: Option<usize>, is_entry: bool) -> Self {
        Self {
            name: name.to_string(),
            locals: Vec::new(),
            scopes: vec![Vec::new()],
            visible: HashMap::new(),
            consts: HashMap::new(),
            int_inits: HashMap::new(),
            unset: HashMap::new(),
            returns: Vec::new(),
            loop_depth: 0,
            params_close,
            is_entry,
        }
    }

    fn declare(&mut self, name: &str, ty: Ty, mutable: bool) -> LocalId {
        let id = LocalId(self.locals.len() as u32);
        self.locals.push(Local {
            name: name.to_string(),
            ty,
            mutable,
        });
        if let Some(scope) = self.scopes.last_mut() {
            scope.push((name.to_string(), id));
            self.visible.entry(name.to_string()).or_default().push(id);
        }
        id
    }

    fn push_scope(&mut self) {
        self.scopes.push(Vec::new());
    }

    fn pop_scope(&mut self) {
        for (name, _) in self.scopes.pop().unwrap_or_default() {
            if let Some(ids) = self.visible.get_mut(&name) {
                ids.pop();
            }
        }
    }

    fn lookup(&self, name: &str) -> Option<LocalId> {
        self.visible.get(name).and_then(|ids| ids.last().copied())
    }

    fn visible_names(&self) -> Vec<String> {
        self.scopes
            .iter()
            .flatten()
            .map(|(n, _)| n.clone())
            .collect()
    }
}

/// Checks one parsed program against a schema.
pub(crate) struct Checker<'a> {
    src: &'a SourceText,
    schema: &'a Schema,
    fns: BTreeMap<String, FnDef<'a>>,
    instances: Vec<Option<Function>>,
    instance_keys: HashMap<(String, Vec<Ty>), usize>,
    /// Instances of each helper, for the cap.
    instance_counts: HashMap<String, usize>,
    instance_overflow_reported: HashSet<String>,
    used: HashSet<String>,
    diags: Vec<Diagnostic>,
    /// "Did you mean" searches left: each compares a name with every
    /// visible one, so thousands of unknown names took minutes.
    suggestions_left: usize,
    /// Names of the unknown functions called, in order.
    unknown_calls: Vec<String>,
    /// Calls of schema functions.
    schema_calls: usize,
}

/// Unknown names that get a "did you mean"; past these, a program is not
/// a near miss.
const MAX_SUGGESTIONS: usize = 64;

/// Check `ast` (parsed from `src`) against `schema`.
pub(crate) fn check(
    src: &SourceText,
    ast: &AST,
    schema: &Schema,
) -> (Option<Program>, Vec<Diagnostic>) {
    let mut checker = Checker {
        src,
        schema,
        fns: BTreeMap::new(),
        instances: Vec::new(),
        instance_keys: HashMap::new(),
        instance_counts: HashMap::new(),
        instance_overflow_reported: HashSet::new(),
        used: HashSet::new(),
        diags: Vec::new(),
        suggestions_left: MAX_SUGGESTIONS,
        unknown_calls: Vec::new(),
        schema_calls: 0,
    };
    // One AST per script function, sharing the function definitions: the
    // only exact way to reach a body, since rhai does not export the type
    // holding it (see `collect_functions`).
    let per_function: Vec<AST> = ast
        .iter_fn_def()
        .map(|f| {
            let (name, arity) = (f.name.clone(), f.params.len());
            // `clone_functions_only_filtered` ignores its filter when the
            // target module is empty (rhai 1.27), so retain on a clone.
            let mut one = ast.clone();
            one.clear_statements();
            one.retain_functions(move |_, _, n, a| n == name.as_str() && a == arity);
            one
        })
        .collect();
    let top = checker.collect_functions(ast, &per_function);
    if checker.reject_recursion() {
        return (None, checker.diags);
    }
    let (entry, inputs) = match &schema.kind {
        ProgramKind::Controller { entry, .. } => {
            checker.reject_top_level_code(&top);
            match checker.check_controller(entry) {
                Some(x) => x,
                None => return (None, checker.diags),
            }
        }
        ProgramKind::Reward => (checker.check_reward(&top), Vec::new()),
    };
    checker.warn_unused();
    checker.wrong_schema();
    let functions: Vec<Function> = checker
        .instances
        .into_iter()
        .map(|f| f.unwrap_or_else(unchecked))
        .collect();
    let mut program = Program {
        functions,
        entry,
        inputs,
        op_bound: 0,
        schema_functions: schema.functions.iter().map(|f| f.name.clone()).collect(),
    };
    program.op_bound = super::bound::operation_bound(&program);
    let mut diags = checker.diags;
    for (i, f) in program.functions.iter().enumerate() {
        api_calls::check_function(f, schema, &mut diags);
        int_vectors::check_function(f, i == program.entry, src, &mut diags);
    }
    // A closure is reported both as a function pointer and as an anonymous
    // function; one error per line says it.
    let mut closure_lines = HashSet::new();
    diags.sort_by_key(|d| d.span.start);
    diags.retain(|d| d.code != Code::Closure || closure_lines.insert(src.line_col(d.span.start).0));
    // A saturated bound is "more than can be counted", whatever the budget.
    if program.op_bound == u64::MAX || program.op_bound > schema.max_operations {
        diags.push(
            Diagnostic::error(
                Code::OperationBound,
                Span::new(0, 0),
                format!(
                    "one call may run up to {} operations, over the budget of {}",
                    program.op_bound, schema.max_operations
                ),
            )
            .with_label("the whole program")
            .with_help("make loop ranges smaller or move work out of loops"),
        );
    }
    if diags.iter().any(Diagnostic::is_error) {
        (None, diags)
    } else {
        (Some(program), diags)
    }
}

/// Stands in for an instance whose check was cut short by an error; the
/// program is rejected then, so it is never compiled.
fn unchecked() -> Function {
    Function {
        name: "<unchecked>".into(),
        params: Vec::new(),
        locals: Vec::new(),
        body: Block::default(),
        ret: Ty::Error,
    }
}

impl<'a> Checker<'a> {
    fn span(&self, pos: Position) -> Span {
        self.src.span_at(pos)
    }

    fn error(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    /// Whether one more "did you mean" search may run.
    fn take_suggestion(&mut self) -> bool {
        let left = self.suggestions_left > 0;
        self.suggestions_left = self.suggestions_left.saturating_sub(1);
        left
    }

    /// Collect script functions and the top-level statements. Function
    /// bodies are only reachable through `AST::walk` (rhai does not export
    /// their payload type), so each walked top-level statement is assigned
    /// to the function whose body span contains it.
    fn collect_functions(&mut self, ast: &'a AST, per_function: &'a [AST]) -> Vec<&'a rhai::Stmt> {
        let mut defs: Vec<(&'a rhai::ScriptFuncDef, Position, Vec<&'a rhai::Stmt>)> = per_function
            .iter()
            .filter_map(|one| {
                let def = one.iter_fn_def().next()?;
                let mut body = Vec::new();
                // `one` has no top-level statements, so every statement the
                // walk reports at depth 1 is in this function's body.
                one.walk(&mut |path: &[ASTNode]| {
                    if let [ASTNode::Stmt(stmt)] = path {
                        body.push(unsafe_extend(stmt));
                    }
                    true
                });
                Some((&**def, def.body.start_position(), body))
            })
            .collect();
        defs.sort_by_key(|(_, start, _)| (start.line(), start.position()));
        for (def, start, body) in defs {
            let name = def.name.to_string();
            let (name_span, params_close) = self.fn_header(&name, start);
            if name.starts_with("anon$") {
                self.error(
                    Diagnostic::error(
                        Code::Closure,
                        self.span(start),
                        "closures are not part of lingo",
                    )
                    .with_label("anonymous function")
                    .with_help("write a named helper `fn` and call it"),
                );
                continue;
            }
            if builtins::is_reserved(&name) || self.schema.function_decl(&name).is_some() {
                self.error(
                    Diagnostic::error(
                        Code::RedefinedBuiltin,
                        name_span,
                        format!("`{name}` is already defined by lingo"),
                    )
                    .with_label("redefines a builtin or schema function")
                    .with_help("give the helper another name"),
                );
                continue;
            }
            if self.fns.contains_key(&name) {
                self.error(
                    Diagnostic::error(
                        Code::DuplicateFunction,
                        name_span,
                        format!("`{name}` is defined twice"),
                    )
                    .with_label("second definition")
                    .with_help("lingo functions cannot be overloaded by arity; rename one"),
                );
                continue;
            }
            self.fns.insert(
                name,
                FnDef {
                    params: def.params.iter().map(|p| p.to_string()).collect(),
                    body,
                    name_span,
                    params_close,
                },
            );
        }
        ast.statements().iter().collect()
    }

    /// The span of `name` in `fn name(...)` and the offset of the `)`
    /// closing its parameters, found from the body's position: the `)` is
    /// the last one before the body's `{`, the `(` the last one before it
    /// (parameters hold no parentheses), the name the word before that.
    /// Searching the text for "fn name" missed `fn  name` and `fn\tname`,
    /// and a fix then added parameters inside the body.
    fn fn_header(&self, name: &str, body_start: Position) -> (Span, Option<usize>) {
        let text = self.src.text();
        let limit = self.src.span_at(body_start).start.min(text.len());
        let head = &text[..limit];
        let Some(close) = head.rfind(')') else {
            return (Span::point(limit), None);
        };
        let Some(open) = head[..close].rfind('(') else {
            return (Span::point(limit), Some(close));
        };
        let before = head[..open].trim_end();
        let word_start = before
            .rfind(|c: char| !(c.is_alphanumeric() || c == '_'))
            .map_or(0, |i| i + 1);
        let span = if &before[word_start..] == name {
            Span::new(word_start, before.len())
        } else {
            Span::point(open)
        };
        (span, Some(close))
    }

    /// Report every cycle in the call graph; true when there was one.
    fn reject_recursion(&mut self) -> bool {
        let mut graph: BTreeMap<String, Vec<String>> = BTreeMap::new();
        for (name, def) in &self.fns {
            let mut calls = Vec::new();
            for stmt in &def.body {
                stmt.walk(&mut Vec::new(), &mut |path: &[ASTNode]| {
                    if let Some(ASTNode::Expr(
                        rhai::Expr::FnCall(fc, _) | rhai::Expr::MethodCall(fc, _),
                    )) = path.last()
                    {
                        if self.fns.contains_key(fc.name.as_str()) {
                            calls.push(fc.name.to_string());
                        }
                    }
                    true
                });
            }
            calls.sort();
            calls.dedup();
            graph.insert(name.clone(), calls);
        }
        let mut reported = HashSet::new();
        let mut found = false;
        for start in graph.keys().map(String::as_str) {
            // Depth-first search for a path back to `start`.
            let mut stack = vec![(start.to_string(), vec![start.to_string()])];
            let mut visited = HashSet::new();
            while let Some((node, path)) = stack.pop() {
                for next in graph.get(node.as_str()).into_iter().flatten() {
                    if next == start {
                        let mut cycle = path.clone();
                        cycle.push(next.clone());
                        let mut key = cycle[..cycle.len() - 1].to_vec();
                        key.sort();
                        if reported.insert(key) {
                            found = true;
                            let span = self.fns[start].name_span;
                            let direct = cycle.len() == 2;
                            self.error(
                                Diagnostic::error(
                                    Code::Recursion,
                                    span,
                                    if direct {
                                        format!("`{start}` calls itself")
                                    } else {
                                        format!("`{start}` calls itself through {}", cycle.join(" -> "))
                                    },
                                )
                                .with_label("recursive function")
                                .with_note(format!("call cycle: {}", cycle.join(" -> ")))
                                .with_help("lingo programs must finish in a bounded number of steps; use a `for` loop over a constant range"),
                            );
                        }
                    } else if visited.insert(next.clone()) {
                        let mut p = path.clone();
                        p.push(next.clone());
                        stack.push((next.clone(), p));
                    }
                }
            }
        }
        found
    }

    fn reject_top_level_code(&mut self, top: &[&rhai::Stmt]) {
        for stmt in top {
            if matches!(stmt, rhai::Stmt::Noop(_)) {
                continue;
            }
            let span = self.span(stmt.position());
            let mut d = Diagnostic::error(
                Code::TopLevelCode,
                span,
                "controller programs define functions only",
            )
            .with_label("code outside any function");
            d = if matches!(stmt, rhai::Stmt::Var(..)) {
                d.with_help("Rhai functions cannot see top-level variables; declare it inside `fn controller`")
            } else {
                d.with_help("move this into `fn controller`, which the host calls each step")
            };
            self.error(d);
        }
    }

    /// Check the entry controller; returns the entry instance and the
    /// schema input bound to each parameter.
    fn check_controller(&mut self, entry: &str) -> Option<(usize, Vec<usize>)> {
        let Some(def) = self.fns.get(entry) else {
            let near = self.fns.keys().map(String::as_str).collect::<Vec<_>>();
            let mut d = Diagnostic::error(
                Code::MissingEntry,
                Span::point(0),
                format!("no `fn {entry}(...)` in the program"),
            )
            .with_label("the host calls this function every step")
            .with_help(format!(
                "define `fn {entry}({}) {{ ... }}` returning the action",
                self.schema
                    .inputs
                    .iter()
                    .take(3)
                    .map(|i| i.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
            if let Some(n) = nearest(entry, &near) {
                d = d.with_note(format!(
                    "a function `{n}` exists; the entry must be named `{entry}`"
                ));
            }
            self.error(d);
            return None;
        };
        let (params, name_span, params_close) =
            (def.params.clone(), def.name_span, def.params_close);
        let mut inputs = Vec::new();
        let mut types = Vec::new();
        let mut ok = true;
        let input_names: Vec<&str> = self.schema.inputs.iter().map(|i| i.name.as_str()).collect();
        for p in &params {
            match self.schema.inputs.iter().position(|i| &i.name == p) {
                Some(i) => {
                    inputs.push(i);
                    types.push(self.schema.ty(&self.schema.inputs[i].ty));
                }
                None => {
                    ok = false;
                    let span = self.param_span(name_span, p);
                    let mut d = Diagnostic::error(
                        Code::UnknownInput,
                        span,
                        format!("`{p}` is not an input of {}", self.schema.name),
                    )
                    .with_label("unknown input")
                    .with_note(format!("inputs: {}", input_names.join(", ")));
                    if let Some(n) = nearest(p, &input_names) {
                        d = d.with_fix(format!("use the input `{n}`"), span, n);
                    }
                    self.error(d);
                }
            }
        }
        if !ok {
            return None;
        }
        self.used.insert(entry.to_string());
        let (index, ret) = self.instantiate(entry, types, true, params_close)?;
        if let ProgramKind::Controller { output, .. } = &self.schema.kind {
            let want = self.schema.ty(output);
            if ret != Ty::Error && !ret.coerces_to(want) {
                let what = if ret == Ty::Unit {
                    "nothing".to_string()
                } else {
                    format!("a `{ret}`")
                };
                self.error(
                    Diagnostic::error(
                        Code::WrongOutput,
                        name_span,
                        format!(
                            "`{entry}` returns {what}, but {} expects a `{want}`",
                            self.schema.name
                        ),
                    )
                    .with_label(format!("must return {want}"))
                    .with_help(match want {
                        Ty::Vec(n) => format!(
                            "return a {n}-component vector, e.g. `let out = zeros({n}); ... out`"
                        ),
                        _ => format!("return a {want}"),
                    }),
                );
            }
        }
        Some((index, inputs))
    }

    fn param_span(&self, name_span: Span, param: &str) -> Span {
        let text = self.src.text();
        let from = name_span.end.min(text.len());
        let close = text[from..].find(')').map_or(text.len(), |i| from + i);
        let mut at = from;
        while let Some(i) = text[at..close].find(param) {
            let s = at + i;
            let before = text[..s]
                .chars()
                .next_back()
                .is_some_and(|c| c.is_alphanumeric() || c == '_');
            let after = text[s + param.len()..]
                .chars()
                .next()
                .is_some_and(|c| c.is_alphanumeric() || c == '_');
            if !before && !after {
                return Span::new(s, s + param.len());
            }
            at = s + param.len();
        }
        name_span
    }

    /// Check a reward program's top level as the function `main`.
    fn check_reward(&mut self, top: &[&'a rhai::Stmt]) -> usize {
        let index = self.instances.len();
        self.instances.push(None);
        let mut cx = FnCx::new("main", None, true);
        let checked = self.block(&mut cx, top);
        self.never_assigned(&mut cx);
        let function = Function {
            name: "main".into(),
            params: Vec::new(),
            locals: cx.locals,
            body: checked.block,
            ret: Ty::Unit,
        };
        let plans = self.plan_bound(&function.body, &mut HashMap::new());
        self.instances[index] = Some(function);
        if plans > u64::from(self.schema.max_plans) {
            let end = self.src.text().trim_end().len();
            self.error(
                Diagnostic::error(
                    Code::PlanLimit,
                    Span::point(end.min(self.src.text().len())),
                    if plans == u64::MAX {
                        "the program may plan more times than can be counted".to_string()
                    } else {
                        format!("the program may plan up to {plans} times")
                    },
                )
                .with_label("too many plans")
                .with_note(format!(
                    "{} allows at most {} `execute_plan` calls in one program",
                    self.schema.name, self.schema.max_plans
                ))
                .with_help("a task takes a few plans; call `execute_plan` outside loops"),
            );
        }
        // Only schemas with a planning call need one (the Code-as-Policies
        // baselines run their commands directly).
        let has_plan = self
            .schema
            .functions
            .iter()
            .any(|f| f.kind == crate::lang::schema::FunctionKind::Plan);
        if has_plan && plans == 0 && !self.diags.iter().any(Diagnostic::is_error) {
            let end = self.src.text().trim_end().len();
            self.error(
                Diagnostic::error(
                    Code::NoExecutePlan,
                    Span::point(end),
                    "the reward program never calls `execute_plan`",
                )
                .with_label("nothing is planned")
                .with_help(
                    "end the program with `execute_plan();` (2 s) or `execute_plan(seconds);`",
                )
                .with_fix_edits(
                    "plan for the default duration",
                    vec![super::diagnostic::Edit {
                        span: Span::point(end),
                        replacement: "\nexecute_plan();".into(),
                    }],
                    super::diagnostic::Applicability::MaybeIncorrect,
                ),
            );
        }
        index
    }

    /// An upper bound on the plans one run makes: loops multiply, an `if`
    /// takes its larger branch. Each helper instance is counted once
    /// (helpers that call the previous one twice once took exponential
    /// time here).
    fn plan_bound(&self, b: &Block, memo: &mut HashMap<usize, u64>) -> u64 {
        let mut n: u64 = 0;
        for st in &b.stmts {
            let c = match st {
                Stmt::Let(_, e) | Stmt::Expr(e) | Stmt::Return(e) => self.plan_bound_expr(e, memo),
                Stmt::Assign(place, _, e) => {
                    let i = match place {
                        super::ir::Place::Index(_, i) => self.plan_bound_expr(i, memo),
                        _ => 0,
                    };
                    i.saturating_add(self.plan_bound_expr(e, memo))
                }
                Stmt::For {
                    start,
                    end,
                    inclusive,
                    body,
                    ..
                } => super::ir::trip_count(*start, *end, *inclusive)
                    .saturating_mul(self.plan_bound(body, memo)),
                Stmt::Break | Stmt::Continue => 0,
            };
            n = n.saturating_add(c);
        }
        if let Some(t) = &b.tail {
            n = n.saturating_add(self.plan_bound_expr(t, memo));
        }
        n
    }

    fn plan_bound_expr(&self, e: &TExpr, memo: &mut HashMap<usize, u64>) -> u64 {
        use super::ir::Expr as E;
        let kids = |this: &Self, items: &[TExpr], memo: &mut HashMap<usize, u64>| {
            items
                .iter()
                .map(|x| this.plan_bound_expr(x, memo))
                .fold(0u64, u64::saturating_add)
        };
        match &e.kind {
            E::Schema(i, args) => {
                let own = u64::from(self.schema.functions[*i].kind == FunctionKind::Plan);
                own.saturating_add(kids(self, args, memo))
            }
            E::Call(i, args) => {
                let callee = match memo.get(i) {
                    Some(&c) => c,
                    None => {
                        memo.insert(*i, 0); // no recursion; be safe if there were
                        let c = self
                            .instances
                            .get(*i)
                            .and_then(Option::as_ref)
                            .map_or(0, |f| self.plan_bound(&f.body, memo));
                        memo.insert(*i, c);
                        c
                    }
                };
                callee.saturating_add(kids(self, args, memo))
            }
            E::VecLit(items) | E::Builtin(_, items) => kids(self, items, memo),
            E::ToFloat(x) | E::Neg(x) | E::Not(x) | E::Swizzle { base: x, .. } => {
                self.plan_bound_expr(x, memo)
            }
            E::Binary(_, a, b) | E::And(a, b) | E::Or(a, b) | E::Index(a, b) => self
                .plan_bound_expr(a, memo)
                .saturating_add(self.plan_bound_expr(b, memo)),
            E::If(c, t, f) => {
                let branch = self.plan_bound(t, memo).max(self.plan_bound(f, memo));
                self.plan_bound_expr(c, memo).saturating_add(branch)
            }
            E::Block(b) => self.plan_bound(b, memo),
            _ => 0,
        }
    }

    /// Whether a call of `name` with `types` may be typed: each new list of
    /// argument types checks the body again, so both the instances of one
    /// helper and all instances are capped (a chain of helpers each calling
    /// the previous with two type lists would double at every level).
    fn may_instantiate(&mut self, name: &str, types: &[Ty], span: Span) -> bool {
        if self
            .instance_keys
            .contains_key(&(name.to_string(), types.to_vec()))
        {
            return true;
        }
        let of_this = self.instance_counts.get(name).copied().unwrap_or(0);
        let (over, what) = if of_this >= MAX_INSTANCES_PER_HELPER {
            (true, format!("`{name}` is called with {} different lists of argument types; lingo types a helper at most {MAX_INSTANCES_PER_HELPER} ways", of_this + 1))
        } else if self.instances.len() >= MAX_INSTANCES {
            (true, format!("the helpers are called with more than {MAX_INSTANCES} different lists of argument types in all"))
        } else {
            (false, String::new())
        };
        if over {
            if self.instance_overflow_reported.insert(name.to_string()) {
                self.error(
                    Diagnostic::error(Code::TooManyInstances, span, what)
                        .with_label(format!(
                            "called with ({})",
                            types.iter().map(Ty::to_string).collect::<Vec<_>>().join(", ")
                        ))
                        .with_help("pass floats where a helper takes numbers (`1.0`, not `1`), so every call has the same types"),
                );
            }
            return false;
        }
        *self.instance_counts.entry(name.to_string()).or_default() += 1;
        true
    }

    /// The instance of `name` for these argument types, checking its body
    /// the first time. Returns the instance index and its return type.
    fn instantiate(
        &mut self,
        name: &str,
        types: Vec<Ty>,
        is_entry: bool,
        params_close: Option<usize>,
    ) -> Option<(usize, Ty)> {
        let key = (name.to_string(), types.clone());
        if let Some(&i) = self.instance_keys.get(&key) {
            return Some((i, self.instances[i].as_ref().map_or(Ty::Error, |f| f.ret)));
        }
        let def = self.fns.get(name)?;
        let (params, body) = (def.params.clone(), def.body.clone());
        let index = self.instances.len();
        self.instances.push(None);
        self.instance_keys.insert(key, index);
        let mut cx = FnCx::new(name, params_close, is_entry);
        let param_ids: Vec<LocalId> = params
            .iter()
            .zip(&types)
            .map(|(p, t)| cx.declare(p, *t, true))
            .collect();
        let checked = self.block(&mut cx, &body);
        self.never_assigned(&mut cx);
        let ret = self.return_type(&mut cx, &checked);
        let mut body = checked.block;
        stmt::coerce_returns(&mut body, ret);
        self.instances[index] = Some(Function {
            name: name.to_string(),
            params: param_ids,
            locals: cx.locals,
            body,
            ret,
        });
        Some((index, ret))
    }

    /// A reward program most of whose calls the schema does not know was
    /// written for another robot: one diagnostic says so, rather than a
    /// wall of "cannot find function" whose suggestions cannot be right.
    fn wrong_schema(&mut self) {
        if self.schema.kind != ProgramKind::Reward {
            return;
        }
        let unknown = self.unknown_calls.len();
        if unknown < 2 || unknown <= self.schema_calls {
            return;
        }
        let mut names: Vec<&str> = self.unknown_calls.iter().map(String::as_str).collect();
        names.sort_unstable();
        names.dedup();
        let total = unknown + self.schema_calls;
        self.error(
            Diagnostic::error(
                Code::WrongSchema,
                Span::new(0, 0),
                format!(
                    "{unknown} of the {total} reward-term calls are not in {}: the program looks written for another schema",
                    self.schema.name
                ),
            )
            .with_label("the whole program")
            .with_note(format!("unknown: `{}`", names.join("`, `")))
            .with_help("check it against the schema of the robot it was written for (`lingo schema --list`)"),
        );
    }

    /// Locals declared with no value that nothing assigns.
    fn never_assigned(&mut self, cx: &mut FnCx) {
        let mut left: Vec<(LocalId, (Span, bool))> = cx.unset.drain().collect();
        left.sort_by_key(|(_, (span, _))| span.start);
        for (id, (init, was_none)) in left {
            let name = &cx.locals[id.0 as usize].name;
            self.error(
                Diagnostic::error(
                    if was_none {
                        Code::PythonNone
                    } else {
                        Code::TypeMismatch
                    },
                    init,
                    format!(
                        "`{name}` starts as `{}` and is never assigned a value",
                        if was_none { "None" } else { "()" }
                    ),
                )
                .with_label("no value")
                .with_help(format!(
                    "give `{name}` the number, bool or vector it starts with, or remove it"
                )),
            );
        }
    }

    fn return_type(&mut self, cx: &mut FnCx, body: &stmt::Checked) -> Ty {
        let mut sites = std::mem::take(&mut cx.returns);
        if !body.diverges {
            let span = body.block.tail.as_ref().map_or(Span::point(0), |t| t.span);
            sites.push((body.ty, span));
        }
        let mut ret: Option<Ty> = None;
        for (ty, span) in sites {
            ret = match ret {
                None => Some(ty),
                Some(r) => match unify(r, ty) {
                    Some(u) => Some(u),
                    None => {
                        let mut d = Diagnostic::error(
                            Code::TypeMismatch,
                            span,
                            format!("`{}` returns `{r}` elsewhere but `{ty}` here", cx.name),
                        )
                        .with_label(format!("this is `{ty}`"))
                        .with_help("every path through a function must return the same type");
                        if matches!((r, ty), (Ty::Int, Ty::Float) | (Ty::Float, Ty::Int)) {
                            d = int_float_help(d, None, self.src);
                        }
                        self.error(d);
                        Some(Ty::Error)
                    }
                },
            };
        }
        ret.unwrap_or(Ty::Unit)
    }

    fn warn_unused(&mut self) {
        let called: HashSet<String> = self.instance_keys.keys().map(|(n, _)| n.clone()).collect();
        for (name, def) in &self.fns {
            if !called.contains(name) && !self.used.contains(name) {
                self.diags.push(
                    Diagnostic::warning(
                        Code::UnusedFunction,
                        def.name_span,
                        format!("function `{name}` is never called"),
                    )
                    .with_label("unused, so not checked")
                    .with_help("remove it, or call it from the entry"),
                );
            }
        }
    }
}

/// Keep a `&Stmt` from the walk callback for the AST's lifetime. The walk
/// hands out `&'a Stmt` behind an `ASTNode` whose lifetime the callback
/// signature shortens; the statement itself lives in the AST for `'a`
/// (the per-function ASTs are owned by `check` for the whole check).
fn unsafe_extend<'a>(stmt: &&rhai::Stmt) -> &'a rhai::Stmt {
    // SAFETY: `stmt` points into the `AST` borrowed for `'a` by
    // `collect_functions`; nothing is moved or dropped while the checker
    // runs, so the reference stays valid for `'a`.
    unsafe { &*(*stmt as *const rhai::Stmt) }
}

/// The common type of two branches or returns. An `int` and a `float`
/// have none: Rhai keeps each value's own type, so an `if` yielding `1` on
/// one path and `0.5` on the other is an int on the first, and `x / 2` or
/// an overflow then differ from the float lingo would make of it (the
/// fuzzer found it).
pub(crate) fn unify(a: Ty, b: Ty) -> Option<Ty> {
    match (a, b) {
        _ if a == b => Some(a),
        (Ty::Error, t) | (t, Ty::Error) => Some(t),
        _ => None,
    }
}

/// The help for an `int` meeting a `float` where one type is needed, and
/// a fix when the int is a literal.
pub(crate) fn int_float_help(
    mut d: Diagnostic,
    int_side: Option<&TExpr>,
    src: &SourceText,
) -> Diagnostic {
    d = d.with_help(
        "Rhai would keep the int an int on that path (so `/` and overflow differ); write it as a float",
    );
    if let Some(TExpr {
        kind: super::ir::Expr::Int(_),
        span,
        ..
    }) = int_side
    {
        let literal = src.slice(*span).to_string();
        if literal.chars().all(|c| c.is_ascii_digit() || c == '-') {
            d = d.with_fix(
                format!("write `{literal}.0`"),
                *span,
                format!("{literal}.0"),
            );
        }
    }
    d
}

/// The candidate nearest to `name`, if near enough to be a likely typo.
pub(crate) fn nearest<'n>(name: &str, candidates: &[&'n str]) -> Option<&'n str> {
    let lower = name.to_ascii_lowercase();
    candidates
        .iter()
        .map(|c| {
            (
                strsim::damerau_levenshtein(&lower, &c.to_ascii_lowercase()),
                *c,
            )
        })
        .filter(|(d, c)| {
            let c = c.to_ascii_lowercase();
            // One name inside the other counts only when it is most of
            // it: `tan` is inside `set_l2_distance_reward`, but not what
            // it means.
            let (short, long) = if c.len() <= lower.len() {
                (c.as_str(), lower.as_str())
            } else {
                (lower.as_str(), c.as_str())
            };
            *d <= (c.len().max(name.len()) / 3).max(1)
                || (long.contains(short) && short.len() >= 3 && 2 * short.len() >= long.len())
        })
        .min_by_key(|(d, c)| (*d, c.len()))
        .map(|(_, c)| c)
}

/// A placeholder for an expression that already has a diagnostic.
pub(crate) fn error_expr(span: Span) -> TExpr {
    TExpr {
        kind: super::ir::Expr::Unit,
        ty: Ty::Error,
        span,
    }
}
