
,f