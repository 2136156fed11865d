import "motion.pl"

proc quadruple(x: number) -> number {
    return double(double(x))
}
