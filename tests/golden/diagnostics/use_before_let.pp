out = base * 2;
let base = A B;
