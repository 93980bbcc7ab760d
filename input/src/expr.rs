//! Number fields: a number, or an arithmetic expression in `pi`, named
//! parameters, `+ - * /`, unary minus and parentheses.
//!
//! ```text
//! sum     = product (('+' | '-') product)*
//! product = unary (('*' | '/') unary)*
//! unary   = '-' unary | '+' unary | atom
//! atom    = number | name | '(' sum ')'
//! ```
//!
//! Expressions are kept as trees so that a later stage can carry a parameter
//! as a symbol instead of its value; today every field is evaluated.

use std::collections::BTreeMap;

/// A parsed number expression.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// A literal number.
    Number(f64),
    /// `pi` or a parameter name.
    Name(String),
    /// Unary minus.
    Neg(Box<Expr>),
    /// A binary operation.
    Binary(BinaryOp, Box<Expr>, Box<Expr>),
}

/// The four arithmetic operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinaryOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
}

/// The longest expression accepted (characters): enough for any formula a
/// robot or scenario file needs, and a bound on the work and the recursion
/// that parsing, evaluating and dropping it take.
pub const MAX_LENGTH: usize = 1000;

/// The deepest nesting of parentheses and unary signs accepted.
pub const MAX_DEPTH: usize = 64;

/// The longest chain of parameters defined through each other.
pub const MAX_CHAIN: usize = 64;

/// Parses an expression; the error says what was expected and where.
pub fn parse(text: &str) -> Result<Expr, String> {
    let length = text.chars().count();
    if length > MAX_LENGTH {
        return Err(format!(
            "it has {length} characters; an expression has at most {MAX_LENGTH}"
        ));
    }
    let tokens = tokenize(text)?;
    let mut parser = Parser {
        tokens,
        pos: 0,
        depth: 0,
    };
    let expr = parser.sum()?;
    match parser.peek() {
        None => Ok(expr),
        Some(token) => Err(format!(
            "unexpected `{}` after a complete expression",
            token.text()
        )),
    }
}

impl Expr {
    /// The names the expression refers to, `pi` included.
    pub fn names(&self, out: &mut Vec<String>) {
        match self {
            Expr::Number(_) => {}
            Expr::Name(name) => out.push(name.clone()),
            Expr::Neg(inner) => inner.names(out),
            Expr::Binary(_, a, b) => {
                a.names(out);
                b.names(out);
            }
        }
    }

    /// Evaluates with the values of the names given by `value_of`.
    pub fn evaluate<E>(&self, value_of: &mut impl FnMut(&str) -> Result<f64, E>) -> Result<f64, E> {
        Ok(match self {
            Expr::Number(x) => *x,
            Expr::Name(name) => value_of(name)?,
            Expr::Neg(inner) => -inner.evaluate(value_of)?,
            Expr::Binary(op, a, b) => {
                let (a, b) = (a.evaluate(value_of)?, b.evaluate(value_of)?);
                match op {
                    BinaryOp::Add => a + b,
                    BinaryOp::Sub => a - b,
                    BinaryOp::Mul => a * b,
                    BinaryOp::Div => a / b,
                }
            }
        })
    }
}

/// Why a parameter set cannot be evaluated.
#[derive(Debug, PartialEq)]
pub enum ScopeError {
    /// The expression names something undefined.
    Unknown(String),
    /// Parameters defined through each other; the cycle in order.
    Circular(Vec<String>),
    /// A chain of parameters longer than [`MAX_CHAIN`], from the first.
    TooDeep(Vec<String>),
}

/// Named parameters with cycle-checked evaluation.
#[derive(Debug, Default)]
pub struct Scope {
    definitions: BTreeMap<String, Expr>,
    values: BTreeMap<String, f64>,
}

impl Scope {
    /// A scope over parsed parameter definitions.
    pub fn new(definitions: BTreeMap<String, Expr>) -> Self {
        Scope {
            definitions,
            values: BTreeMap::new(),
        }
    }

    /// The defined names, sorted, with `pi`.
    pub fn defined_names(&self) -> String {
        let mut names: Vec<&str> = vec!["pi"];
        names.extend(self.definitions.keys().map(String::as_str));
        names.join(", ")
    }

    /// The value of a parameter (or `pi`).
    pub fn value(&mut self, name: &str) -> Result<f64, ScopeError> {
        self.resolve(name, &mut Vec::new())
    }

    /// Evaluates an expression in this scope.
    pub fn evaluate(&mut self, expr: &Expr) -> Result<f64, ScopeError> {
        expr.evaluate(&mut |name| self.resolve(name, &mut Vec::new()))
    }

    fn resolve(&mut self, name: &str, stack: &mut Vec<String>) -> Result<f64, ScopeError> {
        if name == "pi" {
            return Ok(std::f64::consts::PI);
        }
        if let Some(value) = self.values.get(name) {
            return Ok(*value);
        }
        if let Some(start) = stack.iter().position(|n| n == name) {
            let mut cycle = stack[start..].to_vec();
            cycle.push(name.to_string());
            return Err(ScopeError::Circular(cycle));
        }
        let expr = self
            .definitions
            .get(name)
            .cloned()
            .ok_or_else(|| ScopeError::Unknown(name.to_string()))?;
        if stack.len() >= MAX_CHAIN {
            let mut chain = stack[..3].to_vec();
            chain.push("...".to_string());
            chain.push(name.to_string());
            return Err(ScopeError::TooDeep(chain));
        }
        stack.push(name.to_string());
        let value = expr.evaluate(&mut |inner| self.resolve(inner, stack))?;
        stack.pop();
        self.values.insert(name.to_string(), value);
        Ok(value)
    }
}

#[derive(Clone, Debug, PartialEq)]
enum Token {
    Number(f64, String),
    Name(String),
    Symbol(char),
}

impl Token {
    fn text(&self) -> String {
        match self {
            Token::Number(_, text) | Token::Name(text) => text.clone(),
            Token::Symbol(c) => c.to_string(),
        }
    }
}

fn tokenize(text: &str) -> Result<Vec<Token>, String> {
    let chars: Vec<char> = text.chars().collect();
    let mut tokens = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_digit() || c == '.' {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_digit() || chars[i] == '.') {
                i += 1;
            }
            // An exponent: e or E, an optional sign, digits.
            if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
                let mut j = i + 1;
                if j < chars.len() && (chars[j] == '+' || chars[j] == '-') {
                    j += 1;
                }
                if j < chars.len() && chars[j].is_ascii_digit() {
                    while j < chars.len() && chars[j].is_ascii_digit() {
                        j += 1;
                    }
                    i = j;
                }
            }
            let literal: String = chars[start..i].iter().collect();
            let value = literal
                .parse::<f64>()
                .map_err(|_| format!("`{literal}` is not a number"))?;
            tokens.push(Token::Number(value, literal));
        } else if c.is_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            tokens.push(Token::Name(chars[start..i].iter().collect()));
        } else if "+-*/()".contains(c) {
            tokens.push(Token::Symbol(c));
            i += 1;
        } else {
            return Err(format!(
                "unexpected character `{c}`; allowed are numbers, names, + - * / and parentheses"
            ));
        }
    }
    Ok(tokens)
}

struct Parser {
    tokens: Vec<Token>,
    pos: usize,
    /// Open parentheses and unary signs around the current position.
    depth: usize,
}

impl Parser {
    fn peek(&self) -> Option<&Token> {
        self.tokens.get(self.pos)
    }

    fn eat(&mut self, symbol: char) -> bool {
        if self.peek() == Some(&Token::Symbol(symbol)) {
            self.pos += 1;
            true
        } else {
            false
        }
    }

    fn sum(&mut self) -> Result<Expr, String> {
        let mut left = self.product()?;
        loop {
            let op = if self.eat('+') {
                BinaryOp::Add
            } else if self.eat('-') {
                BinaryOp::Sub
            } else {
                return Ok(left);
            };
            let right = self.product()?;
            left = Expr::Binary(op, Box::new(left), Box::new(right));
        }
    }

    fn product(&mut self) -> Result<Expr, String> {
        let mut left = self.unary()?;
        loop {
            let op = if self.eat('*') {
                BinaryOp::Mul
            } else if self.eat('/') {
                BinaryOp::Div
            } else {
                return Ok(left);
            };
            let right = self.unary()?;
            left = Expr::Binary(op, Box::new(left), Box::new(right));
        }
    }

    /// Enters one level of nesting, refusing more than [`MAX_DEPTH`].
    fn nested<T>(
        &mut self,
        inner: impl FnOnce(&mut Self) -> Result<T, String>,
    ) -> Result<T, String> {
        if self.depth >= MAX_DEPTH {
            return Err(format!(
                "parentheses and signs nest more than {MAX_DEPTH} deep"
            ));
        }
        self.depth += 1;
        let result = inner(self);
        self.depth -= 1;
        result
    }

    fn unary(&mut self) -> Result<Expr, String> {
        if self.eat('-') {
            self.nested(|p| Ok(Expr::Neg(Box::new(p.unary()?))))
        } else if self.eat('+') {
            self.nested(Self::unary)
        } else {
            self.atom()
        }
    }

    fn atom(&mut self) -> Result<Expr, String> {
        let token = self.peek().cloned();
        self.pos += 1;
        match token {
            Some(Token::Number(value, _)) => Ok(Expr::Number(value)),
            Some(Token::Name(name)) => Ok(Expr::Name(name)),
            Some(Token::Symbol('(')) => {
                let inner = self.nested(Self::sum)?;
                if self.eat(')') {
                    Ok(inner)
                } else {
                    Err("missing `)`".to_string())
                }
            }
            Some(other) => Err(format!(
                "expected a number, a name or `(`, found `{}`",
                other.text()
            )),
            None => Err("expected a number, a name or `(`, found the end".to_string()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn value(text: &str) -> f64 {
        let mut scope = Scope::new(BTreeMap::from([("l1".to_string(), Expr::Number(0.5))]));
        let expr = parse(text).unwrap_or_else(|e| unreachable!("{text}: {e}"));
        scope
            .evaluate(&expr)
            .unwrap_or_else(|e| unreachable!("{text}: {e:?}"))
    }

    #[test]
    fn precedence_and_unary_minus_follow_arithmetic() {
        assert_eq!(value("-pi/2"), -std::f64::consts::FRAC_PI_2);
        assert_eq!(value("1 + 2 * 3"), 7.0);
        assert_eq!(value("(1 + 2) * 3"), 9.0);
        assert_eq!(value("2 * -l1"), -1.0);
        assert_eq!(value("1e-3 + 2.5E2"), 250.001);
        assert_eq!(value("8 / 2 / 2"), 2.0);
        assert_eq!(value("1 - 2 - 3"), -4.0);
    }

    #[test]
    fn malformed_expressions_say_what_was_expected() {
        assert!(parse("1 +").is_err_and(|e| e.contains("found the end")));
        assert!(parse("(1 + 2").is_err_and(|e| e.contains("missing `)`")));
        assert!(parse("2 ^ 3").is_err_and(|e| e.contains("`^`")));
        assert!(parse("l1 l2").is_err_and(|e| e.contains("unexpected `l2`")));
    }

    #[test]
    fn nesting_and_length_are_bounded_with_a_message() {
        let deep = format!("{}1{}", "(".repeat(13_400), ")".repeat(13_400));
        assert!(parse(&deep).is_err_and(|e| e.contains("at most 1000")));
        let parens = format!("{}1{}", "(".repeat(65), ")".repeat(65));
        assert!(parse(&parens).is_err_and(|e| e.contains("nest more than 64")));
        assert!(parse(&"-".repeat(999)).is_err_and(|e| e.contains("nest more than 64")));
        let inside = format!("{}1{}", "(".repeat(60), ")".repeat(60));
        assert!(parse(&inside).is_ok());
        let sum = vec!["1"; 66_000].join("+");
        assert!(parse(&sum).is_err());
        assert_eq!(value(&vec!["1"; 400].join("+")), 400.0);
    }

    #[test]
    fn a_long_chain_of_parameters_is_refused_not_recursed() {
        let defs: BTreeMap<String, Expr> = (0..30_000)
            .map(|i| {
                (
                    format!("p{i}"),
                    parse(&format!("p{} + 1", i + 1)).unwrap_or(Expr::Number(0.0)),
                )
            })
            .chain([("p30000".to_string(), Expr::Number(0.0))])
            .collect();
        let mut scope = Scope::new(defs);
        assert!(matches!(scope.value("p0"), Err(ScopeError::TooDeep(_))));
        assert_eq!(scope.value("p29990"), Ok(10.0));
    }

    #[test]
    fn circular_parameters_are_reported_as_a_cycle() {
        let defs = BTreeMap::from([
            ("a".to_string(), parse("b + 1").unwrap_or(Expr::Number(0.0))),
            ("b".to_string(), parse("2 * a").unwrap_or(Expr::Number(0.0))),
        ]);
        let mut scope = Scope::new(defs);
        assert_eq!(
            scope.value("a"),
            Err(ScopeError::Circular(vec![
                "a".into(),
                "b".into(),
                "a".into()
            ]))
        );
    }
}
