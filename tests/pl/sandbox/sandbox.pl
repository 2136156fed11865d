while true {  # error: "instruction budget of 200000 exceeded"
}
---
var i = 0
while i >= 0 { i += 1 }  # error: "instruction budget"
---
proc deep(n: int) -> int {
    return 1 + deep(n + 1)  # error: "recursion limit"
}
deep(0)
---
open("/etc/passwd")  # error: "unknown proc or ability 'open'"
---
import_module("os")  # error: "unknown proc or ability 'import_module'"
---
print(range(100000000))  # error: "exceeds the limit"
---
let n = 1000000000
print(len("ab" * n))  # error: "repetition of a str by 1000000000 exceeds the limit"
---
print(len([0] * 1000))  # expect: 1000
