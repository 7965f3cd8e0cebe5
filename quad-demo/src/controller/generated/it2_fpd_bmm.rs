pub fn eval(input: &[f64; 2]) -> [f64; 1] { [input[0]] }
