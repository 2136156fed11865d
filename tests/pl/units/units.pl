print(60 mm)  # expect: 0.06
print(2 m)  # expect: 2.0
print(180 deg)  # expect: 3.141592653589793
print(1.5 rad)  # expect: 1.5
print(250 ms)  # expect: 0.25
print(3 s)  # expect: 3.0
print(10 N)  # expect: 10.0
print(-60 mm)  # expect: -0.06
print(1 m + 500 mm)  # expect: 1.5
---
let s = 3
print(s * 2 s)  # expect: 6.0
---
let d = 5 km  # error: "unexpected"
