# Function lengths (lines from signature to closing brace at column 0), longest first.
import re,sys,glob
rows=[]
files=sorted(set(glob.glob('*/src/*.cc')+glob.glob('tools/*.cc')+glob.glob('tools/*/*.cc')+glob.glob('hardware/tools/*.cc')+glob.glob('tests/*/*.cc')))
skip=('}','#','/','namespace','using','struct','class','enum','template','typedef','TEST','extern','const char* kUsage','static_assert')
for f in files:
    if f.startswith('tests/'): continue
    L=open(f).read().split('\n')
    i=0
    while i<len(L):
        l=L[i]
        if l and not l[0].isspace() and not l.startswith(skip) and '(' in l and not l.rstrip().endswith(';'):
            k=i
            while k<min(len(L),i+5) and not L[k].rstrip().endswith('{'): k+=1
            if k<len(L) and L[k].rstrip().endswith('{'):
                j=k+1
                while j<len(L) and L[j]!='}': j+=1
                m=re.search(r'([A-Za-z_0-9:~]+)\(', l)
                rows.append((j-i+1,f,i+1,m.group(1) if m else l[:40]))
                i=j
        i+=1
rows.sort(reverse=True)
n=int(sys.argv[1]) if len(sys.argv)>1 else 15
for r in rows[:n]: print("%4d  %s:%d  %s"%r)
print("functions over 100 lines: %d"%sum(1 for r in rows if r[0]>100))
