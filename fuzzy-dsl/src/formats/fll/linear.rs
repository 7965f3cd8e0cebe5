//! fuzzylite `Function` formulas that are linear in the inputs, read as linear consequents.

use fuzzy_core::Linear;

use crate::formats::common::parse_number;

/// Deepest nesting of a `Function` formula.
const MAX_FORMULA_DEPTH: usize = 32;

/// Reads a fuzzylite `Function` formula that is linear in the inputs (`2*x + y/4 - 1`,
/// with `pi` and `e`) as a [`Linear`] consequent.
///
/// # Errors
/// Why it is not: an unknown name (outputs included: the engine's consequents see only
/// the inputs), a function call, a product or quotient of two input-dependent terms, a
/// power, or a syntax error.
pub(super) fn linear_formula(formula: &str, inputs: &[&str]) -> Result<Linear, String> {
    let mut tokens = Vec::new();
    let bytes: Vec<char> = formula.chars().collect();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if c.is_whitespace() {
            i += 1;
        } else if "+-*/()^".contains(c) {
            tokens.push(c.to_string());
            i += 1;
        } else if c.is_ascii_digit() || c == '.' {
            let start = i;
            while i < bytes.len()
                && (bytes[i].is_ascii_digit()
                    || bytes[i] == '.'
                    || matches!(bytes[i], 'e' | 'E')
                    || (matches!(bytes[i], '+' | '-')
                        && i > start
                        && matches!(bytes[i - 1], 'e' | 'E')))
            {
                i += 1;
            }
            tokens.push(bytes[start..i].iter().collect());
        } else if c.is_alphanumeric() || c == '_' {
            let start = i;
            while i < bytes.len()
                && (bytes[i].is_alphanumeric() || bytes[i] == '_' || bytes[i] == '.')
            {
                i += 1;
            }
            tokens.push(bytes[start..i].iter().collect());
        } else {
            return Err(format!("unexpected '{c}'"));
        }
    }
    let mut parser = Formula {
        tokens,
        pos: 0,
        inputs,
        depth: 0,
    };
    let (coefficients, constant) = parser.sum()?;
    if let Some(t) = parser.tokens.get(parser.pos) {
        return Err(format!("unexpected '{t}'"));
    }
    if !constant.is_finite() || coefficients.iter().any(|c| !c.is_finite()) {
        return Err("a coefficient is not finite".to_owned());
    }
    Ok(Linear {
        coefficients,
        constant,
    })
}

/// A linear form: coefficients by input, and a constant.
type Form = (Vec<f64>, f64);

pub(super) struct Formula<'i> {
    tokens: Vec<String>,
    pos: usize,
    inputs: &'i [&'i str],
    depth: usize,
}

impl Formula<'_> {
    pub(super) fn peek(&self) -> Option<&str> {
        self.tokens.get(self.pos).map(String::as_str)
    }

    fn sum(&mut self) -> Result<Form, String> {
        let mut acc = self.product()?;
        while let Some(op) = self
            .peek()
            .filter(|t| *t == "+" || *t == "-")
            .map(str::to_owned)
        {
            self.pos += 1;
            let rhs = self.product()?;
            let sign = if op == "+" { 1.0 } else { -1.0 };
            for (a, b) in acc.0.iter_mut().zip(&rhs.0) {
                *a += sign * b;
            }
            acc.1 += sign * rhs.1;
        }
        Ok(acc)
    }

    fn product(&mut self) -> Result<Form, String> {
        let mut acc = self.unary()?;
        while let Some(op) = self
            .peek()
            .filter(|t| *t == "*" || *t == "/")
            .map(str::to_owned)
        {
            self.pos += 1;
            let rhs = self.unary()?;
            let constant = |f: &Form| f.0.iter().all(|c| *c == 0.0);
            acc = if op == "*" {
                if constant(&rhs) {
                    scale(acc, rhs.1)
                } else if constant(&acc) {
                    scale(rhs, acc.1)
                } else {
                    return Err("a product of two input-dependent terms".to_owned());
                }
            } else if constant(&rhs) && rhs.1 != 0.0 {
                scale(acc, 1.0 / rhs.1)
            } else {
                return Err("a division by an input-dependent term or by zero".to_owned());
            };
        }
        Ok(acc)
    }

    fn unary(&mut self) -> Result<Form, String> {
        match self.peek() {
            Some("-") => {
                self.pos += 1;
                Ok(scale(self.unary()?, -1.0))
            }
            Some("+") => {
                self.pos += 1;
                self.unary()
            }
            _ => {
                let atom = self.atom()?;
                if self.peek() == Some("^") {
                    return Err("a power".to_owned());
                }
                Ok(atom)
            }
        }
    }

    pub(super) fn atom(&mut self) -> Result<Form, String> {
        let n = self.inputs.len();
        let Some(token) = self.tokens.get(self.pos).cloned() else {
            return Err("the formula ends too early".to_owned());
        };
        self.pos += 1;
        if token == "(" {
            self.depth += 1;
            if self.depth > MAX_FORMULA_DEPTH {
                return Err(format!(
                    "parentheses nested deeper than {MAX_FORMULA_DEPTH}"
                ));
            }
            let inner = self.sum()?;
            if self.peek() != Some(")") {
                return Err("expected ')'".to_owned());
            }
            self.pos += 1;
            self.depth -= 1;
            return Ok(inner);
        }
        if let Some(v) = parse_number(&token)
            .filter(|_| token.starts_with(|c: char| c.is_ascii_digit() || c == '.'))
        {
            return Ok((vec![0.0; n], v));
        }
        match token.as_str() {
            "pi" => return Ok((vec![0.0; n], std::f64::consts::PI)),
            "e" => return Ok((vec![0.0; n], std::f64::consts::E)),
            _ => {}
        }
        if self.peek() == Some("(") {
            return Err(format!("the function '{token}'"));
        }
        let idx = self
            .inputs
            .iter()
            .position(|i| *i == token)
            .ok_or_else(|| format!("'{token}' is not an input"))?;
        let mut coefficients = vec![0.0; n];
        coefficients[idx] = 1.0;
        Ok((coefficients, 0.0))
    }
}

fn scale((coefficients, constant): Form, k: f64) -> Form {
    (
        coefficients.into_iter().map(|c| c * k).collect(),
        constant * k,
    )
}
