let p = pose(1, 2, 3)
print(p)  # expect: pose(1, 2, 3, 0, 0, 0)
print(p.x, p.y, p.z)  # expect: 1.0 2.0 3.0
let q = p * translate(z: -60 mm)
print(q.z)  # expect: 2.94
print(inverse(p))  # expect: pose(-1, -2, -3, 0, 0, 0)
print(p * inverse(p))  # expect: pose(0, 0, 0, 0, 0, 0)
print(pose(rz: 90 deg).rz)  # expect: 1.5707963267948963
print(position(p))  # expect: [1.0, 2.0, 3.0]
---
let r = pose(0, 0, 0, 0, 0, 90 deg) * translate(x: 1)
print(round(r.x, 6), round(r.y, 6))  # expect: 0.0 1.0
---
let a = rotate(rz: 90 deg) * rotate(rz: 90 deg)
print(round(a.rz, 6))  # expect: 3.141593
---
print(pose(1, 2, 3).quaternion)  # expect: [1.0, 0.0, 0.0, 0.0]
---
let p = pose(1, 2, 3)
print(p.w)  # error: "pose has no field 'w'; available: x, y, z"
---
let p = pose()
print(p * 2)  # error: "unsupported operand types for '\*': pose and int"
---
print(inverse(5))  # error: "argument 'p' of inverse must be pose, not int"
---
print(pose(1, 2) + pose())  # error: "unsupported operand types for '\+': pose and pose"
