//! Rule text: `if front_left is near and not right is far then steer is hard_right with 0.5`.
//!
//! Grammar (keywords are case-insensitive; names may contain letters, digits, `_`, `-`, `.`):
//!
//! ```text
//! rule        := "if" expr "then" consequent ("and" consequent)* weight?
//! expr        := conjunction ("or" conjunction)*
//! conjunction := unary ("and" unary)*
//! unary       := "not" unary | hedge "(" expr ")" | "(" expr ")" | NAME "is" hedge* NAME
//! consequent  := NAME "is" hedge* NAME | "(" consequent ")"
//! weight      := "with" NUMBER | "(" NUMBER ")"
//! hedge       := "not" | "very" | "somewhat" | "extremely" | "intensify" | "seldom" | "any"
//! ```
//!
//! `and` binds tighter than `or`. MATLAB's verbose form
//! `If (left is near) then (steer is right) (1)` parses too.

use alloc::string::String;
use alloc::vec::Vec;
use core::fmt::Write;

use crate::Real;
use crate::error::{FuzzyError, Name};
use crate::operators::Hedge;
use crate::rule::{Consequent, Hedges, Node, Rule};
use crate::seq::Seq;
use crate::variable::{InputVariable, OutputVariable};

#[derive(Debug, Clone, Copy, PartialEq)]
enum Tok<'s> {
    Word(&'s str),
    Number(f64),
    Open,
    Close,
    End,
}

struct Lexer<'s> {
    toks: Vec<(Tok<'s>, usize)>,
    pos: usize,
    len: usize,
}

fn lex(text: &str) -> Result<Lexer<'_>, FuzzyError> {
    let mut toks = Vec::new();
    let bytes = text.as_bytes();
    let mut i = 0;
    let col = |byte: usize| text[..byte].chars().count() + 1;
    while i < bytes.len() {
        let c = bytes[i];
        if c.is_ascii_whitespace() {
            i += 1;
        } else if c == b'(' {
            toks.push((Tok::Open, col(i)));
            i += 1;
        } else if c == b')' {
            toks.push((Tok::Close, col(i)));
            i += 1;
        } else if c.is_ascii_digit()
            || c == b'.'
            || ((c == b'-' || c == b'+') && bytes.get(i + 1).is_some_and(u8::is_ascii_digit))
        {
            let start = i;
            i += 1;
            while i < bytes.len()
                && (bytes[i].is_ascii_digit()
                    || matches!(bytes[i], b'.' | b'e' | b'E')
                    || (matches!(bytes[i], b'+' | b'-') && matches!(bytes[i - 1], b'e' | b'E')))
            {
                i += 1;
            }
            let s = &text[start..i];
            let v: f64 = s.parse().map_err(|_| FuzzyError::Parse {
                column: col(start),
                expected: "a number",
                found: Name::new(s),
            })?;
            toks.push((Tok::Number(v), col(start)));
        } else if c.is_ascii_alphabetic() || c == b'_' {
            let start = i;
            while i < bytes.len()
                && (bytes[i].is_ascii_alphanumeric() || matches!(bytes[i], b'_' | b'-' | b'.'))
            {
                i += 1;
            }
            toks.push((Tok::Word(&text[start..i]), col(start)));
        } else {
            let ch = text[i..].chars().next().unwrap_or('?');
            let mut buf = [0u8; 4];
            return Err(FuzzyError::Parse {
                column: col(i),
                expected: "a name, a number or a parenthesis",
                found: Name::new(ch.encode_utf8(&mut buf)),
            });
        }
    }
    let len = text.chars().count();
    Ok(Lexer { toks, pos: 0, len })
}

impl<'s> Lexer<'s> {
    fn peek(&self) -> (Tok<'s>, usize) {
        self.toks
            .get(self.pos)
            .copied()
            .unwrap_or((Tok::End, self.len + 1))
    }
    fn peek2(&self) -> Tok<'s> {
        self.toks.get(self.pos + 1).map_or(Tok::End, |t| t.0)
    }
    fn bump(&mut self) -> (Tok<'s>, usize) {
        let t = self.peek();
        self.pos += 1;
        t
    }
    fn err(&self, expected: &'static str) -> FuzzyError {
        let (tok, column) = self.peek();
        let found = match tok {
            Tok::Word(w) => Name::new(w),
            Tok::Number(_) => Name::new("number"),
            Tok::Open => Name::new("("),
            Tok::Close => Name::new(")"),
            Tok::End => Name::new(""),
        };
        FuzzyError::Parse {
            column,
            expected,
            found,
        }
    }
    fn keyword(&mut self, kw: &str) -> bool {
        if let (Tok::Word(w), _) = self.peek()
            && w.eq_ignore_ascii_case(kw)
        {
            self.pos += 1;
            return true;
        }
        false
    }
    fn expect_keyword(&mut self, kw: &str, expected: &'static str) -> Result<(), FuzzyError> {
        if self.keyword(kw) {
            Ok(())
        } else {
            Err(self.err(expected))
        }
    }
    /// Takes a `)`, or gives the error at the token standing where it should be.
    fn expect_close(&mut self) -> Result<(), FuzzyError> {
        if self.peek().0 == Tok::Close {
            self.pos += 1;
            Ok(())
        } else {
            Err(self.err("`)`"))
        }
    }
    fn name(&mut self, expected: &'static str) -> Result<&'s str, FuzzyError> {
        match self.peek() {
            (Tok::Word(w), _) if !is_keyword(w) => {
                self.pos += 1;
                Ok(w)
            }
            _ => Err(self.err(expected)),
        }
    }
    fn hedges(&mut self) -> Vec<Hedge> {
        let mut hs = Vec::new();
        while let (Tok::Word(w), _) = self.peek() {
            // A hedge word followed by `then`/`and`/end is a term name, not a hedge.
            match (Hedge::from_keyword(w), self.peek2()) {
                (Some(h), Tok::Word(next))
                    if !is_keyword(next) || Hedge::from_keyword(next).is_some() =>
                {
                    hs.push(h);
                    self.pos += 1;
                }
                _ => break,
            }
        }
        hs
    }
}

fn is_keyword(w: &str) -> bool {
    ["if", "then", "is", "and", "or", "with"]
        .iter()
        .any(|k| k.eq_ignore_ascii_case(w))
}

const MAX_NESTING: usize = 64;

struct Parser<'x, 's, 'a, T> {
    lx: Lexer<'s>,
    inputs: &'x [InputVariable<'a, T>],
    outputs: &'x [OutputVariable<'a, T>],
    nodes: Vec<Node>,
}

impl<T: Real> Parser<'_, '_, '_, T> {
    fn weight(&mut self) -> Result<T, FuzzyError> {
        if let (Tok::Number(w), c) = self.lx.peek() {
            self.lx.bump();
            checked_weight(w, c)
        } else {
            Err(self.lx.err("a weight between 0 and 1"))
        }
    }

    fn expr(&mut self, depth: usize) -> Result<(), FuzzyError> {
        self.conjunction(depth)?;
        while self.lx.keyword("or") {
            self.conjunction(depth)?;
            self.nodes.push(Node::Or);
        }
        Ok(())
    }

    fn conjunction(&mut self, depth: usize) -> Result<(), FuzzyError> {
        self.unary(depth)?;
        while self.lx.keyword("and") {
            self.unary(depth)?;
            self.nodes.push(Node::And);
        }
        Ok(())
    }

    fn unary(&mut self, depth: usize) -> Result<(), FuzzyError> {
        if depth > MAX_NESTING {
            return Err(self.lx.err("less nesting (at most 64 levels)"));
        }
        if self.lx.keyword("not") {
            self.unary(depth + 1)?;
            self.nodes.push(Node::Not);
            return Ok(());
        }
        // A hedge on a parenthesised expression, as `format_rule` writes it: `very (a or b)`.
        if let (Tok::Word(w), _) = self.lx.peek()
            && self.lx.peek2() == Tok::Open
            && let Some(h) = Hedge::from_keyword(w)
            && h != Hedge::Not
        {
            self.lx.bump();
            self.unary(depth + 1)?;
            self.nodes.push(Node::Hedge(h));
            return Ok(());
        }
        if self.lx.peek().0 == Tok::Open {
            self.lx.bump();
            self.expr(depth + 1)?;
            self.lx.expect_close()?;
            return Ok(());
        }
        let (_, col) = self.lx.peek();
        let var = self.lx.name("an input variable name, `not` or `(`")?;
        let input = self
            .inputs
            .iter()
            .position(|v| &*v.name == var)
            .ok_or_else(|| parse_error(col, "the name of an input variable", var))?;
        self.lx.expect_keyword("is", "`is`")?;
        let hedges = self.lx.hedges();
        let (_, tcol) = self.lx.peek();
        let term = self.lx.name("a term name")?;
        let t = self.inputs[input]
            .term_index(term)
            .ok_or_else(|| parse_error(tcol, "a term of that input variable", term))?;
        self.nodes.push(Node::Is {
            input: input as u8,
            term: t as u8,
        });
        for h in hedges.iter().rev() {
            self.nodes.push(if *h == Hedge::Not {
                Node::Not
            } else {
                Node::Hedge(*h)
            });
        }
        Ok(())
    }

    fn consequent(&mut self) -> Result<Consequent, FuzzyError> {
        if self.lx.peek().0 == Tok::Open && matches!(self.lx.peek2(), Tok::Word(_)) {
            self.lx.bump();
            let c = self.consequent()?;
            self.lx.expect_close()?;
            return Ok(c);
        }
        let (_, col) = self.lx.peek();
        let var = self.lx.name("an output variable name")?;
        let output = self
            .outputs
            .iter()
            .position(|v| &*v.name == var)
            .ok_or_else(|| parse_error(col, "the name of an output variable", var))?;
        self.lx.expect_keyword("is", "`is`")?;
        let hedges = self.lx.hedges();
        let (_, tcol) = self.lx.peek();
        let term = self.lx.name("a term name")?;
        let t = self.outputs[output]
            .term_index(term)
            .ok_or_else(|| parse_error(tcol, "a term of that output variable", term))?;
        let hedges = Hedges::new(&hedges)
            .ok_or_else(|| parse_error(tcol, "at most 4 hedges before a consequent term", term))?;
        Ok(Consequent {
            output: output as u8,
            term: t as u8,
            hedges,
        })
    }
}

/// Parses one rule against the given variables.
///
/// # Errors
/// [`FuzzyError::Parse`] with the 1-based column and what was expected there.
///
/// ```
/// use braitenberg_fuzzy::{parse_rule, thesis, Node};
/// let sys = thesis::obstacle_avoidance::<f64>().unwrap();
/// let r = parse_rule("if front_left is near and not right is far then steer is hard_right with 0.5",
///                    sys.inputs(), sys.outputs()).unwrap();
/// assert_eq!(&*r.antecedent, &[Node::is(2, 0), Node::is(5, 2), Node::Not, Node::And]);
/// assert_eq!(r.weight, 0.5);
/// let e = parse_rule("if front_left is nearby then steer is left", sys.inputs(), sys.outputs());
/// assert!(e.unwrap_err().to_string().contains("column 18"));
/// ```
pub fn parse_rule<T: Real>(
    text: &str,
    inputs: &[InputVariable<'_, T>],
    outputs: &[OutputVariable<'_, T>],
) -> Result<Rule<'static, T>, FuzzyError> {
    let mut p = Parser {
        lx: lex(text)?,
        inputs,
        outputs,
        nodes: Vec::new(),
    };
    p.lx.expect_keyword("if", "`if`")?;
    p.expr(0)?;
    p.lx.expect_keyword("then", "`and`, `or` or `then`")?;
    let mut consequents = alloc::vec![p.consequent()?];
    while p.lx.keyword("and") {
        consequents.push(p.consequent()?);
    }
    let mut weight = T::ONE;
    let (tok, _) = p.lx.peek();
    if p.lx.keyword("with") {
        weight = p.weight()?;
    } else if tok == Tok::Open {
        p.lx.bump();
        weight = p.weight()?;
        p.lx.expect_close()?;
    }
    if p.lx.peek().0 != Tok::End {
        return Err(p.lx.err("`and`, `with` or the end of the rule"));
    }
    Ok(Rule {
        antecedent: Seq::Owned(p.nodes),
        consequents: Seq::Owned(consequents),
        weight,
    })
}

/// The parse error at `column`: `expected` was wanted there, `found` stands there.
fn parse_error(column: usize, expected: &'static str, found: &str) -> FuzzyError {
    FuzzyError::Parse {
        column,
        expected,
        found: Name::new(found),
    }
}

fn checked_weight<T: Real>(w: f64, column: usize) -> Result<T, FuzzyError> {
    if (0.0..=1.0).contains(&w) {
        Ok(T::from_f64(w))
    } else {
        Err(parse_error(
            column,
            "a weight between 0 and 1",
            "out-of-range weight",
        ))
    }
}

/// Writes a rule back as text that [`parse_rule`] reads.
///
/// ```
/// use braitenberg_fuzzy::{format_rule, parse_rule, thesis};
/// let sys = thesis::wall_following::<f64>().unwrap();
/// let text = format_rule(&sys.rules()[8], sys.inputs(), sys.outputs());
/// assert_eq!(text, "if right is toofar and front is normal then wallsteer is hard_right");
/// ```
pub fn format_rule<T: Real>(
    rule: &Rule<'_, T>,
    inputs: &[InputVariable<'_, T>],
    outputs: &[OutputVariable<'_, T>],
) -> String {
    // Rebuild infix from postfix with a stack of (text, precedence): 3 atom, 2 and, 1 or.
    let mut stack: Vec<(String, u8)> = Vec::new();
    for node in rule.antecedent.iter() {
        match *node {
            Node::Is { input, term } => {
                let v = inputs.get(input as usize);
                let name = v.map_or("?", |v| &*v.name);
                let tname = v
                    .and_then(|v| v.terms.get(term as usize))
                    .map_or("?", |t| &*t.name);
                let mut s = String::new();
                let _ = write!(s, "{name} is {tname}");
                stack.push((s, 3));
            }
            Node::Not | Node::Hedge(_) => {
                let (inner, prec) = stack.pop().unwrap_or_default();
                let word = if let Node::Hedge(h) = *node {
                    h.keyword()
                } else {
                    "not"
                };
                // A hedge directly on a proposition goes after `is`.
                // (A plain proposition has no parenthesis; `very (a or b)` is not one.)
                let s = if prec == 3 && !inner.starts_with("not ") && !inner.contains('(') {
                    match inner.split_once(" is ") {
                        Some((v, t)) => alloc::format!("{v} is {word} {t}"),
                        None => alloc::format!("{word} ({inner})"),
                    }
                } else if *node == Node::Not {
                    alloc::format!("not ({inner})")
                } else {
                    alloc::format!("{word} ({inner})")
                };
                stack.push((s, 3));
            }
            Node::And | Node::Or => {
                let (b, pb) = stack.pop().unwrap_or_default();
                let (a, pa) = stack.pop().unwrap_or_default();
                let (word, prec) = if *node == Node::And {
                    ("and", 2)
                } else {
                    ("or", 1)
                };
                let wrap = |s: String, p: u8| if p < prec { alloc::format!("({s})") } else { s };
                let rhs = if pb <= prec && pb < 3 {
                    alloc::format!("({b})")
                } else {
                    b
                };
                stack.push((alloc::format!("{} {word} {}", wrap(a, pa), rhs), prec));
            }
        }
    }
    let mut out = String::from("if ");
    out.push_str(&stack.pop().unwrap_or_default().0);
    out.push_str(" then ");
    for (i, c) in rule.consequents.iter().enumerate() {
        if i > 0 {
            out.push_str(" and ");
        }
        let v = outputs.get(c.output as usize);
        let _ = write!(out, "{} is ", v.map_or("?", |v| &*v.name));
        for h in c.hedges.iter() {
            let _ = write!(out, "{} ", h.keyword());
        }
        out.push_str(
            v.and_then(|v| v.terms.get(c.term as usize))
                .map_or("?", |t| &*t.name),
        );
    }
    if rule.weight != T::ONE {
        let _ = write!(out, " with {}", rule.weight);
    }
    out
}
