	let x = A;
	x @ B
