proc fact(n: int) -> int {
    if n <= 1 {
        return 1
    }
    return n * fact(n - 1)
}
print(fact(10))  # expect: 3628800
---
proc fib(n: int) -> int {
    if n < 2 {
        return n
    }
    return fib(n - 1) + fib(n - 2)
}
print(fib(12))  # expect: 144
---
proc forever(n: int) -> int {
    return forever(n + 1)  # error: "recursion limit of 200 calls exceeded"
}
print(forever(0))
---
proc is_even(n: int) -> bool {
    if n == 0 {
        return true
    }
    return is_odd(n - 1)
}
proc is_odd(n: int) -> bool {
    if n == 0 {
        return false
    }
    return is_even(n - 1)
}
print(is_even(10), is_odd(7))  # expect: true true
