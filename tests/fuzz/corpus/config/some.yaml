seed: 3
population: 50
friction: 0.5
hand: parallel
rank-by: epsilon
