print("a" + "b")  # expect: ab
print(len("hello"))  # expect: 5
print("ab" * 2)  # expect: abab
print("q\"uote")  # expect: q"uote
print(str(12) + "!")  # expect: 12!
print("x"[0])  # expect: x
print(str([1, "a"]))  # expect: [1, "a"]
print("# not a comment")  # expect: # not a comment
---
print("bad \q escape")  # error: "unknown escape"
---
print("unterminated)  # error: unexpected character
---
let s = "abc"
print(s[5])  # error: "index 5 out of range for a str of length 3"
